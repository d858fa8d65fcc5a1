// The calibration serve corrects with, and --reload: the file is watched (every ~0.5 s,
// by its inode, size and modification time, so both a rename over it and a rewrite in
// place are seen), re-verified with readCalibrationFile, and swapped in atomically. A
// message takes one shared_ptr for its whole correction, so it is corrected wholly by the
// old or wholly by the new calibration. A bad file keeps the old one and is logged once.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "message_correction.h"

namespace fieldcal::serve {

class CalibrationHolder {
 public:
  // Loads `path` (throws InputError with the loader's file:line message).
  explicit CalibrationHolder(std::string path);
  std::shared_ptr<const ActiveCalibration> current() const;
  // Reloads when the file changed since the last look. Returns true when a new
  // calibration was swapped in.
  bool poll();
  unsigned reloads() const;

 private:
  struct Signature {
    bool exists = false;
    unsigned long long dev = 0, ino = 0, size = 0, mtimeNs = 0, ctimeNs = 0;
    bool operator==(const Signature& o) const {
      return exists == o.exists && dev == o.dev && ino == o.ino && size == o.size && mtimeNs == o.mtimeNs &&
             ctimeNs == o.ctimeNs;
    }
  };
  Signature signature() const;

  std::string path_;
  mutable std::mutex mutex_;
  std::shared_ptr<const ActiveCalibration> current_;
  Signature seen_;    // of the last file looked at (good or bad); poller thread only
  unsigned reloads_ = 0;
};

}  // namespace fieldcal::serve
