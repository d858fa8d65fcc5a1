// Latency inside serve: for each corrected or passed message and each downstream client,
// from the moment its last byte was read from the upstream socket to the moment the last
// byte of it was written to that client's socket (send() returned: by the upstream thread
// when the socket took it at once, else by the client's writer thread). Thread-safe.
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

#include "wire.h"

namespace fieldcal::serve {

struct LatencySummary {
  std::size_t count = 0;
  double medianUs = 0, p99Us = 0, maxUs = 0;
};

class LatencyRecorder {
 public:
  void record(Clock::time_point readAt, Clock::time_point writtenAt);
  LatencySummary summary() const;

 private:
  static constexpr std::size_t kMaxSamples = std::size_t(1) << 22;  // ~3 h at 400 msg/s
  mutable std::mutex mutex_;
  std::vector<float> us_;
  std::size_t next_ = 0;  // ring position once full
};

}  // namespace fieldcal::serve
