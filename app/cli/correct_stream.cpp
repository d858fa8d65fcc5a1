#include "correct_stream.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <poll.h>
#include <unistd.h>
#include <vector>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/parallel.h"
#include "fieldcal/io/csv_reader.h"
#include "fieldcal/runtime/reading_checks.h"

namespace fieldcal::cli {

namespace {

bool inputReady(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0;
}

// Lines are taken by the core's CSV reader (fieldcal/io/csv_reader.h), the one the
// snapshot and tracks files are read with: the same dialect, the same messages.
class Engine {
 public:
  Engine(const Corrector& c, const CorrectOptions& o, const OutputSink& sink)
      : corrector_(c), opt_(o), sink_(sink), reader_(o.inputName) {}

  bool closed() const { return closed_; }
  CorrectStats stats;

  // Processes one complete line (without its '\n').
  void line(std::string_view raw) {
    if (raw.size() > opt_.maxLineBytes) fatal({lineNo() + 1, 0, csvLineTooLongText(raw.size(), opt_.maxLineBytes)});
    if (const void* nul = std::memchr(raw.data(), '\0', raw.size())) {
      nulLine(long(static_cast<const char*>(nul) - raw.data()) + 1);
      return;
    }
    CsvReader::Kind kind = CsvReader::Kind::Blank;
    if (!reader_.hasHeader()) {
      // Binary data is called binary, not its first odd line: when a line before the
      // data (a comment, the header) is refused, a NUL byte later in the input read so
      // far is reported instead.
      try {
        kind = reader_.next(raw);
        if (kind == CsvReader::Kind::Header) header();
      } catch (const InputError&) {
        const std::size_t nul = lookahead_.find('\0');
        if (nul != std::string_view::npos) reader_.checkText(lookahead_.substr(0, nul + 1), lineNo() + 1);
        throw;
      }
    } else {
      kind = reader_.next(raw);
    }
    switch (kind) {
      case CsvReader::Kind::Blank:
        passThrough(reader_.text());
        return;
      case CsvReader::Kind::Comment:
        // Units declared before the header apply to the rows; later comments pass through.
        if (!reader_.hasHeader()) {
          if (auto u = csvUnitsComment(reader_.comment(), opt_.inputName)) toCal_ = unitFactor(*u, opt_.calibrationUnit);
        }
        passThrough(reader_.text());
        return;
      case CsvReader::Kind::Header:
        passThrough(opt_.quality ? std::string(reader_.text()) + ",outside,jacobian_det,fold"
                                 : std::string(reader_.text()));
        return;
      case CsvReader::Kind::Row:
        break;
    }
    // Rows are kept as spans of one chunk buffer: no allocation per line on the
    // (single-threaded) reading side.
    const std::string_view text = reader_.text();
    pending_.push_back({reader_.lineNumber(), chunk_.size(), text.size(), reader_.hadCarriageReturn()});
    chunk_.append(text);
    // Bounded by bytes as well as rows: 16384 long lines would otherwise be held at once.
    if (pending_.size() >= kChunkRows || chunk_.size() >= kChunkBytes) flushPending();
  }

  // Parses, corrects and formats what has been collected, in input order. Large chunks
  // are split between threads (parsing and formatting cost more than the correction).
  void flushPending() {
    if (pending_.empty()) return;
    const std::size_t n = pending_.size();
    const unsigned threads = parallelThreads(n, opt_.threads, 4096);
    parts_.resize(threads);
    const std::size_t per = (n + threads - 1) / threads;
    parallelFor(threads, ParallelOptions{threads}, [&](std::size_t t) {
      const std::size_t b = std::min(n, t * per), e = std::min(n, b + per);
      processRange(b, e, parts_[t]);
    });
    for (auto& part : parts_) {
      buf_ += part.out;
      stats.rows += part.rows;
      for (const auto& bad : part.bad) reportBad(bad);  // throws in Stop mode
    }
    pending_.clear();
    chunk_.clear();
  }

  void flushOutput() {
    flushPending();
    if (!buf_.empty() && !closed_) {
      if (!sink_(buf_)) closed_ = true;
    }
    buf_.clear();
  }

  void finish() {
    reader_.finish();
    flushOutput();
  }

  // A line that cannot be complete within the limit: refused (never skipped), after the
  // rows before it are written. `partial` is what has come of it so far.
  [[noreturn]] void tooLong(std::string_view partial) {
    if (const void* nul = std::memchr(partial.data(), '\0', partial.size()))
      fatal({lineNo() + 1, long(static_cast<const char*>(nul) - partial.data()) + 1, kCsvNulByteText});
    fatal({lineNo() + 1, 0, "line longer than the limit of " + std::to_string(opt_.maxLineBytes) + " bytes"});
  }

  // Writes what came before a fatal problem (the pending rows first: an earlier bad row
  // among them is the one reported), then throws it.
  [[noreturn]] void fatal(const CsvProblem& problem) {
    flushPending();
    stopAt(problem);
  }

  long lineNo() const { return reader_.lineNumber(); }
  bool hasHeader() const { return reader_.hasHeader(); }
  // The input read after the next line, until the header is taken (see line()).
  void lookahead(std::string_view rest) { lookahead_ = rest; }
  std::size_t buffered() const { return buf_.size(); }

 private:
  struct Pending {
    long line = 0;
    std::size_t offset = 0, length = 0;  // within chunk_
    bool cr = false;
  };
  // What one thread made of a range of rows.
  struct Part {
    std::string out;
    std::size_t rows = 0;
    std::vector<CsvProblem> bad;
    std::vector<CsvSpan> spans;
    std::string scratch;
  };
  static constexpr std::size_t kChunkRows = 16384;
  static constexpr std::size_t kChunkBytes = std::size_t(4) << 20;
  static constexpr const char* kColumnNames[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};

  // Reads the columns to replace (x,y,z and, when calibrated, qw,qx,qy,qz) of a row whose
  // fields are in part.spans; false with a problem recorded when one is not a number or
  // the reading fails the core's checks (reading_checks.h).
  bool readReading(std::string_view text, long line, Part& part, double in[7], CsvSpan sp[7]) const {
    const int cols = rotate_ ? 7 : 3;
    for (int k = 0; k < cols; ++k) {
      sp[k] = part.spans[k < 3 ? xyz_[k] : quat_[k - 3]];
      std::string_view value = csvFieldValue(text, sp[k], part.scratch);
      double v = 0;
      if (!parseDouble(value, v)) {
        part.bad.push_back({line, sp[k].column, csvNumberProblem(value, kColumnNames[k])});
        return false;
      }
      in[k] = k < 3 ? v * toCal_ : v;
    }
    const Unit unit = opt_.calibrationUnit;
    const ReadingCheck check = rotate_ ? checkPose(in, in + 3, unit) : checkPosition(in, unit);
    if (!check) {
      const bool position =
          check.problem == ReadingProblem::NonFinitePosition || check.problem == ReadingProblem::PositionOutOfRange;
      const int k = position ? check.component : 3 + check.component;
      part.bad.push_back({line, sp[k].column, readingProblemText(check.problem)});
      return false;
    }
    return true;
  }

  // Corrects a good reading and appends its row: the replaced columns in order of
  // position, every other byte kept. False with a problem recorded (and nothing appended)
  // when the correction or its quality is not finite.
  bool writeRow(std::string_view text, long line, bool cr, const double in[7], const CsvSpan sp[7],
                Part& part) const {
    const int cols = rotate_ ? 7 : 3;
    double out[7];
    if (rotate_) corrector_.correctPose(in, in + 3, out, out + 3);
    else corrector_.correct(in, out);
    if (const ReadingCheck c = checkCorrected(out, cols); !c) {
      part.bad.push_back({line, sp[c.component].column, readingProblemText(c.problem)});
      return false;
    }
    ReadingQuality rq;
    if (opt_.quality) {
      rq = opt_.quality->assess(in);
      const double q[2] = {rq.outsideDistance, rq.jacobianDet};
      if (!checkCorrected(q, 2)) {
        part.bad.push_back({line, sp[0].column, "the quality of the correction is not finite"});
        return false;
      }
    }
    int order[7] = {0, 1, 2, 3, 4, 5, 6};
    for (int u = 1; u < cols; ++u)  // insertion sort of at most 7 spans by position
      for (int w = u; w > 0 && sp[order[w]].begin < sp[order[w - 1]].begin; --w) std::swap(order[w], order[w - 1]);
    std::size_t pos = 0;
    for (int idx = 0; idx < cols; ++idx) {
      int k = order[idx];
      part.out.append(text.substr(pos, sp[k].begin - pos));
      appendDouble(part.out, k < 3 ? out[k] / toCal_ : out[k]);
      pos = sp[k].end;
    }
    part.out.append(text.substr(pos));
    if (opt_.quality) {
      part.out += ',';
      appendDouble(part.out, rq.outsideDistance / toCal_);
      part.out += ',';
      appendDouble(part.out, rq.jacobianDet);
      part.out += rq.fold ? ",1" : ",0";
    }
    if (cr) part.out += '\r';
    part.out += '\n';
    ++part.rows;
    return true;
  }

  void processRange(std::size_t b, std::size_t e, Part& part) const {
    part.out.clear();
    part.rows = 0;
    part.bad.clear();
    for (std::size_t i = b; i < e; ++i) {
      const Pending& p = pending_[i];
      const std::string_view text(chunk_.data() + p.offset, p.length);
      CsvProblem problem;
      double in[7];
      CsvSpan sp[7];
      if (!reader_.splitRow(text, p.line, part.spans, problem)) part.bad.push_back(std::move(problem));
      else if (readReading(text, p.line, part, in, sp) && writeRow(text, p.line, p.cr, in, sp, part))
        continue;
      if (opt_.onBadLine == OnBadLine::Stop) return;  // rows after a fatal one are not written
    }
  }

  [[noreturn]] void stopAt(const CsvProblem& bad) {
    pending_.clear();
    chunk_.clear();
    if (!buf_.empty() && !closed_ && !sink_(buf_)) closed_ = true;  // rows before it are complete
    buf_.clear();
    throw InputError(opt_.inputName, bad.line, bad.column, bad.what);
  }

  // A line holding a NUL byte at `column`: a bad row (stopped at, or skipped with
  // --on-error skip, in order with the rows around it); before the header it is fatal.
  void nulLine(long column) {
    reader_.next(std::string_view());  // counts the line, as a blank one
    const CsvProblem problem{lineNo(), column, kCsvNulByteText};
    if (!reader_.hasHeader() || opt_.onBadLine == OnBadLine::Stop) fatal(problem);
    flushPending();
    reportBad(problem);
  }

  void reportBad(const CsvProblem& bad) {
    if (opt_.onBadLine == OnBadLine::Stop) stopAt(bad);
    ++stats.skipped;
    std::string msg = InputError(opt_.inputName, bad.line, bad.column, bad.what + " (line skipped)").what();
    std::fprintf(stderr, "fieldcal-cli correct: warning: %s\n", msg.c_str());
  }

  // A line that is not a row, as it came (with its '\r').
  void passThrough(std::string_view text) {
    flushPending();  // keep the input order
    buf_.append(text);
    if (reader_.hadCarriageReturn()) buf_ += '\r';
    buf_ += '\n';
  }

  void header() {
    for (int k = 0; k < 3; ++k) xyz_[k] = std::size_t(reader_.requireColumn(kColumnNames[k]));
    // Orientation columns qw,qx,qy,qz: corrected when the calibration has an orientation
    // model, otherwise passed through (with one warning).
    if (auto q = reader_.quaternionColumns("q")) {
      if (corrector_.hasOrientation()) {
        rotate_ = true;
        for (int k = 0; k < 4; ++k) quat_[k] = std::size_t((*q)[std::size_t(k)]);
      } else {
        std::fprintf(stderr, "fieldcal-cli correct: warning: the calibration has no orientation model; "
                             "qw,qx,qy,qz are passed through unchanged\n");
      }
    }
  }

  const Corrector& corrector_;
  const CorrectOptions& opt_;
  const OutputSink& sink_;
  CsvReader reader_;
  bool closed_ = false;
  std::size_t xyz_[3] = {0, 1, 2};
  std::size_t quat_[4] = {0, 0, 0, 0};
  bool rotate_ = false;
  double toCal_ = 1.0;
  std::vector<Pending> pending_;
  std::vector<Part> parts_;
  std::string chunk_;  // text of the pending rows
  std::string buf_;
  std::string_view lookahead_;
};

}  // namespace

CorrectStats correctStream(int fd, const Corrector& corrector, const CorrectOptions& options,
                           const OutputSink& sink, bool* outputClosed) {
  Engine engine(corrector, options, sink);
  std::string carry;
  std::vector<char> chunk(1 << 16);
  for (;;) {
    ssize_t got = ::read(fd, chunk.data(), chunk.size());
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(options.inputName, engine.lineNo(), 0, std::string("read failed: ") + std::strerror(errno));
    }
    if (got == 0) break;
    // A NUL byte is found line by line (Engine::line), so the rows before it are written
    // and its line and column are the ones reported.
    std::string_view data(chunk.data(), std::size_t(got));
    std::size_t start = 0;
    for (;;) {
      std::size_t nl = data.find('\n', start);
      if (nl == std::string_view::npos) break;
      if (!engine.hasHeader()) engine.lookahead(data.substr(nl + 1));
      if (carry.empty()) {
        engine.line(data.substr(start, nl - start));
      } else {
        carry.append(data.substr(start, nl - start));
        engine.line(carry);
        carry.clear();
      }
      start = nl + 1;
      if (engine.closed()) break;
    }
    if (engine.closed()) break;
    carry.append(data.substr(start));
    if (carry.size() > options.maxLineBytes) engine.tooLong(carry);
    // Nothing more to read right now: emit what we have, so streams see no delay; and
    // never hold more than a few MiB, so memory stays constant on any input size.
    if (!inputReady(fd) || engine.buffered() > (std::size_t(4) << 20)) engine.flushOutput();
    if (engine.closed()) break;
  }
  engine.lookahead({});
  if (!engine.closed() && !carry.empty()) engine.line(carry);  // last line without '\n'
  if (!engine.closed()) engine.finish();
  if (outputClosed) *outputClosed = engine.closed();
  return engine.stats;
}

}  // namespace fieldcal::cli
