#include "latency.h"

#include <algorithm>

namespace fieldcal::serve {

void LatencyRecorder::record(Clock::time_point readAt, Clock::time_point writtenAt) {
  const float us = std::chrono::duration<float, std::micro>(writtenAt - readAt).count();
  std::lock_guard<std::mutex> lock(mutex_);
  if (us_.size() < kMaxSamples) {
    us_.push_back(us);
  } else {  // keep the most recent samples
    us_[next_] = us;
    next_ = (next_ + 1) % kMaxSamples;
  }
}

LatencySummary LatencyRecorder::summary() const {
  std::vector<float> v;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    v = us_;
  }
  LatencySummary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double f) { return double(v[std::min(v.size() - 1, std::size_t(f * double(v.size() - 1) + 0.5))]); };
  s.medianUs = at(0.5);
  s.p99Us = at(0.99);
  s.maxUs = double(v.back());
  return s;
}

}  // namespace fieldcal::serve
