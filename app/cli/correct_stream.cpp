#include "correct_stream.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <poll.h>
#include <unistd.h>
#include <vector>

#include "fieldcal/errors.h"
#include "fieldcal/io_util.h"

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
      passThrough(raw);
      return;
    }
    Pending p;
    p.line = lineNo_;
    p.text.assign(text);
    p.cr = cr;
    if (!splitRaw(p.text, spans_)) return bad(p, 0, "unterminated quoted field");
    if (spans_.size() != columns_)
      return bad(p, 0, "expected " + std::to_string(columns_) + " fields, got " + std::to_string(spans_.size()));
    for (int k = 0; k < 3; ++k) {
      const Span& s = spans_[xyz_[k]];
      double v = 0;
      if (!parseDouble(trimmed(std::string_view(p.text).substr(s.begin, s.end - s.begin)), v))
        return bad(p, long(s.begin) + 1,
                   std::string("expected a finite number in column '") + "xyz"[k] + "'");
      p.in[k] = v * toCal_;
    }
    for (int k = 0; k < 3; ++k) p.spans[k] = spans_[xyz_[k]];
    pending_.push_back(std::move(p));
    if (pending_.size() >= 65536) flushPending();
  }

  // Corrects what has been collected and writes it, in input order.
  void flushPending() {
    if (pending_.empty()) return;
    in_.resize(3 * pending_.size());
    out_.resize(3 * pending_.size());
    for (std::size_t i = 0; i < pending_.size(); ++i)
      for (int k = 0; k < 3; ++k) in_[3 * i + std::size_t(k)] = pending_[i].in[k];
    corrector_.correctBatch(in_.data(), out_.data(), pending_.size(), opt_.threads);
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      const Pending& p = pending_[i];
      std::size_t pos = 0;
      // Replace the three spans in order of position.
      int order[3] = {0, 1, 2};
      std::sort(order, order + 3, [&](int a, int b) { return p.spans[a].begin < p.spans[b].begin; });
      for (int k : order) {
        buf_.append(p.text, pos, p.spans[k].begin - pos);
        appendDouble(buf_, out_[3 * i + std::size_t(k)] / toCal_);
        pos = p.spans[k].end;
      }
      buf_.append(p.text, pos, std::string::npos);
      if (p.cr) buf_ += '\r';
      buf_ += '\n';
    }
    stats.rows += pending_.size();
    pending_.clear();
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

 private:
  struct Pending {
    long line = 0;
    std::string text;
    bool cr = false;
    double in[3] = {0, 0, 0};
    Span spans[3] = {};
  };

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
    haveHeader_ = true;
  }

  void bad(const Pending& p, long column, const std::string& what) {
    if (opt_.onBadLine == OnBadLine::Stop) {
      flushOutput();  // rows before the bad one are complete and correct
      throw InputError(opt_.inputName, p.line, column, what);
    }
    ++stats.skipped;
    std::string msg = InputError(opt_.inputName, p.line, column, what + " (line skipped)").what();
    std::fprintf(stderr, "fieldcal-cli correct: warning: %s\n", msg.c_str());
  }

  const Corrector& corrector_;
  const CorrectOptions& opt_;
  const OutputSink& sink_;
  long lineNo_ = 0;
  bool haveHeader_ = false;
  bool closed_ = false;
  std::size_t columns_ = 0;
  std::size_t xyz_[3] = {0, 1, 2};
  double toCal_ = 1.0;
  std::vector<Span> spans_;
  std::vector<Pending> pending_;
  std::vector<double> in_, out_;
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
    // Nothing more to read right now: emit what we have, so streams see no delay.
    if (!inputReady(fd)) engine.flushOutput();
    if (engine.closed()) break;
  }
  if (!engine.closed() && !carry.empty()) engine.line(carry);  // last line without '\n'
  if (!engine.closed()) engine.finish();
  if (outputClosed) *outputClosed = engine.closed();
  return engine.stats;
}

}  // namespace fieldcal::cli
