// The choice's progress on one line of stderr (progress_line.h).
#include "progress_line.h"

#include <cstdio>
#include <cstdlib>
#include <string>

#include <sys/ioctl.h>
#include <unistd.h>

namespace fieldcal::cli {

ProgressLine::ProgressLine(const char* prefix) : prefix_(prefix) {
  const char* force = std::getenv("FIELDCAL_PROGRESS");
  on_ = force ? std::string(force) == "1" : ::isatty(STDERR_FILENO) == 1;
  struct winsize ws {};
  if (on_ && ::ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 10) width_ = ws.ws_col - 1;
}

void ProgressLine::show(const Progress& p) {
  char head[96];
  std::snprintf(head, sizeof head, "%s: choosing %zu/%zu ", prefix_, p.done, p.total);
  std::string line = head + p.what;
  if (line.size() > width_) line.resize(width_);  // a wrapped line could not be rewritten
  std::fprintf(stderr, "\r%s\033[K", line.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void ProgressLine::clear() {
  if (!shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

}  // namespace fieldcal::cli
