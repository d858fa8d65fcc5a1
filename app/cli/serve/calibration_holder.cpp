#include "calibration_holder.h"

#include <sys/stat.h>

#include <exception>

#include "net.h"

namespace fieldcal::serve {

CalibrationHolder::CalibrationHolder(std::string path) : path_(std::move(path)) {
  seen_ = signature();
  current_ = std::make_shared<const ActiveCalibration>(readCalibrationFile(path_), path_);
}

std::shared_ptr<const ActiveCalibration> CalibrationHolder::current() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

unsigned CalibrationHolder::reloads() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reloads_;
}

CalibrationHolder::Signature CalibrationHolder::signature() const {
  Signature s;
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return s;
  s.exists = true;
  s.dev = st.st_dev;
  s.ino = st.st_ino;
  s.size = static_cast<unsigned long long>(st.st_size);
  s.mtimeNs = static_cast<unsigned long long>(st.st_mtim.tv_sec) * 1000000000ULL + st.st_mtim.tv_nsec;
  s.ctimeNs = static_cast<unsigned long long>(st.st_ctim.tv_sec) * 1000000000ULL + st.st_ctim.tv_nsec;
  return s;
}

bool CalibrationHolder::poll() {
  const Signature now = signature();
  if (now == seen_) return false;
  seen_ = now;
  if (!now.exists) {
    logLine("reload: %s is gone; keeping the current calibration", path_.c_str());
    return false;
  }
  std::shared_ptr<const ActiveCalibration> next;
  try {
    next = std::make_shared<const ActiveCalibration>(readCalibrationFile(path_), path_);
  } catch (const std::exception& e) {
    // A file caught half-written is seen again when the writer finishes (its time changes).
    logLine("reload: keeping the current calibration: %s", e.what());
    return false;
  }
  unsigned n;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = std::move(next);
    n = ++reloads_;
  }
  logLine("reload: calibration %s re-verified and swapped in (reload %u)", path_.c_str(), n);
  return true;
}

}  // namespace fieldcal::serve
