// The connection to the tracker server: connect, read messages and hand each to
// `onMessage`; on a disconnect (or a refused connection) retry with backoff, 0.25 s
// doubling to 5 s, each attempt logged. Messages from the viewers are sent up with
// send() (byte for byte; dropped, and counted, while disconnected).
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>

#include "net.h"

namespace fieldcal::serve {

class Upstream {
 public:
  using Handler = std::function<void(Message&&)>;
  Upstream(HostPort to, std::size_t maxBody, Handler onMessage);
  // The reader thread's body; returns after stop().
  void run();
  void stop();
  // Forwards a message from a viewer; false when not connected (or the write failed).
  bool send(const std::string& bytes);
  unsigned long long connections() const { return connections_.load(); }

 private:
  bool sleepFor(std::chrono::milliseconds d);  // false when stopped meanwhile

  HostPort to_;
  std::size_t maxBody_;
  Handler onMessage_;
  std::atomic<bool> stop_{false};
  std::atomic<unsigned long long> connections_{0};
  std::mutex mutex_;  // guards fd_ and writes to it, and the stop wait
  std::condition_variable wake_;
  int fd_ = -1;
};

}  // namespace fieldcal::serve
