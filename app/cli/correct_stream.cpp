#include "correct_stream.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <poll.h>
#include <unistd.h>
#include <thread>
#include <vector>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal::cli {

namespace {

struct Span {
  std::size_t begin, end;  // raw field bytes [begin, end) within the line
};

// Splits a line into raw field spans, honouring double quotes. Returns false for an
// unterminated quote.
bool splitRaw(std::string_view line, std::vector<Span>& out) {
  out.clear();
  std::size_t i = 0, start = 0;
  bool quoted = false;
  for (; i < line.size(); ++i) {
    char c = line[i];
    if (c == '"') quoted = !quoted;
    else if (c == ',' && !quoted) {
      out.push_back({start, i});
      start = i + 1;
    }
  }
  out.push_back({start, line.size()});
  return !quoted;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

bool inputReady(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0;
}

class Engine {
 public:
  Engine(const Corrector& c, const CorrectOptions& o, const OutputSink& sink)
      : corrector_(c), opt_(o), sink_(sink) {}

  bool closed() const { return closed_; }
  CorrectStats stats;

  // Processes one complete line (without its '\n').
  void line(std::string_view raw) {
    ++lineNo_;
    std::string_view text = raw;
    bool cr = !text.empty() && text.back() == '\r';
    if (cr) text.remove_suffix(1);
    if (lineNo_ == 1 && text.size() >= 3 && std::memcmp(text.data(), "\xEF\xBB\xBF", 3) == 0) {
      text.remove_prefix(3);
      raw.remove_prefix(3);
    }
    std::string_view t = trimmed(text);
    if (t.empty() || t.front() == '#') {
      if (!haveHeader_ && t.size() > 1 && t.front() == '#') unitComment(t);
      passThrough(raw);
      return;
    }
    if (!haveHeader_) {
      header(text);
      if (opt_.quality) {
        std::string h(text);
        h += ",outside,jacobian_det,fold";
        if (cr) h += '\r';
        passThrough(h);
      } else {
        passThrough(raw);
      }
      return;
    }
    // Rows are kept as spans of one chunk buffer: no allocation per line on the
    // (single-threaded) reading side.
    pending_.push_back({lineNo_, chunk_.size(), text.size(), cr});
    chunk_.append(text);
    // Bounded by bytes as well as rows: 16384 long lines would otherwise be held at once.
    if (pending_.size() >= kChunkRows || chunk_.size() >= kChunkBytes) flushPending();
  }

  // Parses, corrects and formats what has been collected, in input order. Large chunks
  // are split between threads (parsing and formatting cost more than the correction).
  void flushPending() {
    if (pending_.empty()) return;
    const std::size_t n = pending_.size();
    unsigned threads = opt_.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : opt_.threads;
    threads = unsigned(std::min<std::size_t>(threads, std::max<std::size_t>(1, n / 4096)));
    parts_.resize(threads);
    std::size_t per = (n + threads - 1) / threads;
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) {
      std::size_t b = std::min(n, t * per), e = std::min(n, b + per);
      if (t + 1 < threads) pool.emplace_back([this, t, b, e] { processRange(b, e, parts_[t]); });
      else processRange(b, e, parts_[t]);
    }
    for (auto& th : pool) th.join();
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
    if (!haveHeader_)
      throw InputError(opt_.inputName, lineNo_, 0,
                       lineNo_ == 0 ? "input is empty (expected a header with x,y,z columns)"
                                    : "no header row with x,y,z columns");
    flushOutput();
  }

  long lineNo() const { return lineNo_; }
  std::size_t buffered() const { return buf_.size(); }

 private:
  struct Pending {
    long line = 0;
    std::size_t offset = 0, length = 0;  // within chunk_
    bool cr = false;
  };
  struct BadRow {
    long line;
    long column;
    std::string what;
  };
  // What one thread made of a range of rows.
  struct Part {
    std::string out;
    std::size_t rows = 0;
    std::vector<BadRow> bad;
    std::vector<Span> spans;
  };
  static constexpr std::size_t kChunkRows = 16384;
  static constexpr std::size_t kChunkBytes = std::size_t(4) << 20;

  void processRange(std::size_t b, std::size_t e, Part& part) const {
    part.out.clear();
    part.rows = 0;
    part.bad.clear();
    for (std::size_t i = b; i < e; ++i) {
      const Pending& p = pending_[i];
      const std::string_view text(chunk_.data() + p.offset, p.length);
      if (!splitRaw(text, part.spans)) {
        part.bad.push_back({p.line, 0, "unterminated quoted field"});
      } else if (part.spans.size() != columns_) {
        part.bad.push_back({p.line, 0, "expected " + std::to_string(columns_) + " fields, got " +
                                           std::to_string(part.spans.size())});
      } else {
        // Columns to replace: x,y,z and, when calibrated, qw,qx,qy,qz.
        const int cols = rotate_ ? 7 : 3;
        double in[7];
        Span sp[7];
        bool good = true;
        for (int k = 0; k < cols && good; ++k) {
          sp[k] = part.spans[k < 3 ? xyz_[k] : quat_[k - 3]];
          double v = 0;
          if (!parseDouble(trimmed(text.substr(sp[k].begin, sp[k].end - sp[k].begin)), v)) {
            part.bad.push_back({p.line, long(sp[k].begin) + 1,
                                std::string("expected a finite number in column '") + kColumnNames[k] + "'"});
            good = false;
          }
          in[k] = k < 3 ? v * toCal_ : v;
        }
        if (good && rotate_ && !(in[3] * in[3] + in[4] * in[4] + in[5] * in[5] + in[6] * in[6] > 1e-12)) {
          part.bad.push_back({p.line, long(sp[3].begin) + 1, "orientation quaternion is zero"});
          good = false;
        }
        if (good) {
          double out[7];
          if (rotate_) corrector_.correctPose(in, in + 3, out, out + 3);
          else corrector_.correct(in, out);
          // Replace the spans in order of position; every other byte is kept.
          int order[7] = {0, 1, 2, 3, 4, 5, 6};
          for (int u = 1; u < cols; ++u)  // insertion sort of at most 7 spans by position
            for (int w = u; w > 0 && sp[order[w]].begin < sp[order[w - 1]].begin; --w)
              std::swap(order[w], order[w - 1]);
          std::size_t pos = 0;
          for (int idx = 0; idx < cols; ++idx) {
            int k = order[idx];
            part.out.append(text.substr(pos, sp[k].begin - pos));
            appendDouble(part.out, k < 3 ? out[k] / toCal_ : out[k]);
            pos = sp[k].end;
          }
          part.out.append(text.substr(pos));
          if (opt_.quality) {
            ReadingQuality rq = opt_.quality->assess(in);
            part.out += ',';
            appendDouble(part.out, rq.outsideDistance / toCal_);
            part.out += ',';
            appendDouble(part.out, rq.jacobianDet);
            part.out += rq.fold ? ",1" : ",0";
          }
          if (p.cr) part.out += '\r';
          part.out += '\n';
          ++part.rows;
          continue;
        }
      }
      if (opt_.onBadLine == OnBadLine::Stop) return;  // rows after a fatal one are not written
    }
  }

  void reportBad(const BadRow& bad) {
    if (opt_.onBadLine == OnBadLine::Stop) {
      pending_.clear();
      chunk_.clear();
      if (!buf_.empty() && !closed_ && !sink_(buf_)) closed_ = true;  // rows before it are complete
      buf_.clear();
      throw InputError(opt_.inputName, bad.line, bad.column, bad.what);
    }
    ++stats.skipped;
    std::string msg = InputError(opt_.inputName, bad.line, bad.column, bad.what + " (line skipped)").what();
    std::fprintf(stderr, "fieldcal-cli correct: warning: %s\n", msg.c_str());
  }

  void passThrough(std::string_view raw) {
    flushPending();  // keep the input order
    buf_.append(raw);
    buf_ += '\n';
  }

  void unitComment(std::string_view t) {
    std::string_view body = trimmed(t.substr(1));
    auto colon = body.find(':');
    if (colon == std::string_view::npos) return;
    std::string key(trimmed(body.substr(0, colon)));
    for (char& ch : key) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (key != "units" && key != "unit") return;
    auto u = parseUnit(body.substr(colon + 1));
    if (!u) throw InputError(opt_.inputName, lineNo_, 0, "unknown units '" + std::string(trimmed(body.substr(colon + 1))) + "'");
    toCal_ = unitFactor(*u, opt_.calibrationUnit);
  }

  void header(std::string_view text) {
    if (!splitRaw(text, spans_)) throw InputError(opt_.inputName, lineNo_, 0, "unterminated quote in header");
    columns_ = spans_.size();
    int found[3] = {-1, -1, -1};
    for (std::size_t i = 0; i < spans_.size(); ++i) {
      std::string name(trimmed(text.substr(spans_[i].begin, spans_[i].end - spans_[i].begin)));
      for (char& ch : name) ch = char(std::tolower(static_cast<unsigned char>(ch)));
      for (int k = 0; k < 3; ++k)
        if (name == std::string(1, "xyz"[k])) {
          if (found[k] >= 0)
            throw InputError(opt_.inputName, lineNo_, long(spans_[i].begin) + 1,
                             std::string("duplicate column '") + "xyz"[k] + "'");
          found[k] = int(i);
        }
    }
    for (int k = 0; k < 3; ++k)
      if (found[k] < 0)
        throw InputError(opt_.inputName, lineNo_, 0,
                         std::string("missing column '") + "xyz"[k] + "' (the input needs x,y,z columns)");
    for (int k = 0; k < 3; ++k) xyz_[k] = std::size_t(found[k]);
    // Orientation columns qw,qx,qy,qz: corrected when the calibration has an orientation
    // model, otherwise passed through (with one warning).
    int q[4] = {-1, -1, -1, -1};
    for (std::size_t i = 0; i < spans_.size(); ++i) {
      std::string name(trimmed(text.substr(spans_[i].begin, spans_[i].end - spans_[i].begin)));
      for (char& ch : name) ch = char(std::tolower(static_cast<unsigned char>(ch)));
      for (int k = 0; k < 4; ++k)
        if (name == kColumnNames[3 + k]) q[k] = int(i);
    }
    int qFound = int(std::count_if(q, q + 4, [](int c) { return c >= 0; }));
    if (qFound != 0 && qFound != 4)
      throw InputError(opt_.inputName, lineNo_, 0, "orientation needs all of the columns qw,qx,qy,qz");
    if (qFound == 4) {
      if (corrector_.hasOrientation()) {
        rotate_ = true;
        for (int k = 0; k < 4; ++k) quat_[k] = std::size_t(q[k]);
      } else {
        std::fprintf(stderr, "fieldcal-cli correct: warning: the calibration has no orientation model; "
                             "qw,qx,qy,qz are passed through unchanged\n");
      }
    }
    haveHeader_ = true;
  }

  const Corrector& corrector_;
  const CorrectOptions& opt_;
  const OutputSink& sink_;
  long lineNo_ = 0;
  bool haveHeader_ = false;
  bool closed_ = false;
  std::size_t columns_ = 0;
  std::size_t xyz_[3] = {0, 1, 2};
  std::size_t quat_[4] = {0, 0, 0, 0};
  bool rotate_ = false;
  static constexpr const char* kColumnNames[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  double toCal_ = 1.0;
  std::vector<Span> spans_;
  std::vector<Pending> pending_;
  std::vector<Part> parts_;
  std::string chunk_;  // text of the pending rows
  std::string buf_;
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
    std::string_view data(chunk.data(), std::size_t(got));
    if (data.find('\0') != std::string_view::npos)
      throw InputError(options.inputName, engine.lineNo() + 1, 0, "binary data (NUL byte): not CSV text");
    std::size_t start = 0;
    for (;;) {
      std::size_t nl = data.find('\n', start);
      if (nl == std::string_view::npos) break;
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
    carry.append(data.substr(start));
    if (carry.size() > options.maxLineBytes)
      throw InputError(options.inputName, engine.lineNo() + 1, 0,
                       "line longer than " + std::to_string(options.maxLineBytes) + " bytes");
    // Nothing more to read right now: emit what we have, so streams see no delay; and
    // never hold more than a few MiB, so memory stays constant on any input size.
    if (!inputReady(fd) || engine.buffered() > (std::size_t(4) << 20)) engine.flushOutput();
    if (engine.closed()) break;
  }
  if (!engine.closed() && !carry.empty()) engine.line(carry);  // last line without '\n'
  if (!engine.closed()) engine.finish();
  if (outputClosed) *outputClosed = engine.closed();
  return engine.stats;
}

}  // namespace fieldcal::cli
