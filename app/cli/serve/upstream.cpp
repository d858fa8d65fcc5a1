#include "upstream.h"

#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>

namespace fieldcal::serve {

Upstream::Upstream(HostPort to, std::size_t maxBody, Handler onMessage)
    : to_(std::move(to)), maxBody_(maxBody), onMessage_(std::move(onMessage)) {}

bool Upstream::sleepFor(std::chrono::milliseconds d) {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_for(lock, d, [&] { return stop_.load(); });
  return !stop_.load();
}

void Upstream::stop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stop_ = true;
  if (fd_ >= 0) ::shutdown(fd_, SHUT_RDWR);  // wakes the blocked read
  wake_.notify_all();
}

bool Upstream::send(const std::string& bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ < 0) return false;
  return sendAll(fd_, bytes.data(), bytes.size());
}

void Upstream::run() {
  const std::chrono::milliseconds first(250), most(5000);
  std::chrono::milliseconds backoff = first;
  while (!stop_) {
    std::string error;
    const int fd = connectTo(to_, 2000, error);
    if (fd < 0) {
      logLine("upstream %s:%d: cannot connect (%s); retrying in %.2f s", to_.host.c_str(), to_.port, error.c_str(),
                double(backoff.count()) / 1000.0);
      if (!sleepFor(backoff)) break;
      backoff = std::min(backoff * 2, most);
      continue;
    }
    // A server that stops reading cannot hold a viewer's command (and stop()) forever.
    timeval sendTimeout{2, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &sendTimeout, sizeof sendTimeout);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stop_) {
        ::close(fd);
        break;
      }
      fd_ = fd;
    }
    ++connections_;
    logLine("upstream %s:%d: connected%s", to_.host.c_str(), to_.port, connections_ > 1 ? " again" : "");
    backoff = first;
    ReadStatus status;
    for (;;) {
      Message m;
      status = readMessage(fd, m, maxBody_);
      if (status != ReadStatus::Ok) break;
      onMessage_(std::move(m));
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      fd_ = -1;
      ::close(fd);
    }
    if (stop_) break;
    if (status == ReadStatus::TooLarge)
      logLine("upstream %s:%d: a message header claims a body over %zu bytes; the stream is out of step, reconnecting",
              to_.host.c_str(), to_.port, maxBody_);
    logLine("upstream %s:%d: disconnected; reconnecting in %.2f s", to_.host.c_str(), to_.port,
            double(backoff.count()) / 1000.0);
    if (!sleepFor(backoff)) break;
    backoff = std::min(backoff * 2, most);
  }
}

}  // namespace fieldcal::serve
