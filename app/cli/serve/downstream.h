// The viewers: an accept thread, and for each client a writer thread with a bounded
// queue and a reader thread (what the client sends goes upstream). A message goes
// straight into the socket when nothing is queued ahead of it and the socket takes it
// without waiting (MSG_DONTWAIT); otherwise the writer thread sends it. A client that
// disconnects, fails a write, or lets its queue fill (too slow) is dropped alone;
// broadcast() never blocks on a client.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <thread>

#include "latency.h"
#include "net.h"

namespace fieldcal::serve {

class ClientSet {
 public:
  using ToUpstream = std::function<void(const Message&)>;
  ClientSet(int listenFd, std::size_t queueLimit, std::size_t maxBody, LatencyRecorder& latency, ToUpstream up);
  ~ClientSet();
  // The accept thread's body; returns after stop().
  void runAccept();
  // Queues `m` for every live client.
  void broadcast(const std::shared_ptr<const Message>& m);
  // Stops accepting, disconnects every client and joins their threads.
  void stop();
  unsigned long long dropped() const { return dropped_.load(); }

 private:
  struct Client;
  void writerLoop(Client& c);
  void readerLoop(Client& c);
  void kill(Client& c, const char* why);
  void reap(bool all);

  int listenFd_;
  std::size_t queueLimit_, maxBody_;
  LatencyRecorder& latency_;
  ToUpstream up_;
  std::atomic<bool> stop_{false};
  std::atomic<unsigned long long> dropped_{0};
  std::mutex mutex_;  // guards clients_
  std::list<std::shared_ptr<Client>> clients_;
  int wakePipe_[2] = {-1, -1};
};

}  // namespace fieldcal::serve
