// The choice's progress on one line of stderr, rewritten with \r and cleared at the end.
#pragma once

#include <cstddef>

#include "fieldcal/select/progress.h"

namespace fieldcal::cli {

// Shown only when stderr is a terminal, so that redirected output never holds it;
// FIELDCAL_PROGRESS=1 shows it anyway and FIELDCAL_PROGRESS=0 never (docs/USER_GUIDE.md
// "Environment variables"; the interrupt test waits for it to know the choice has begun).
class ProgressLine {
 public:
  explicit ProgressLine(const char* prefix);
  ~ProgressLine() { clear(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  bool on() const { return on_; }
  void show(const Progress& p);
  void clear();

 private:
  const char* prefix_;
  bool on_ = false, shown_ = false;
  std::size_t width_ = 79;
};

}  // namespace fieldcal::cli
