#include "downstream.h"

#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace fieldcal::serve {

struct ClientSet::Client {
  int fd = -1;
  std::string name;
  std::mutex mutex;  // guards queue, queuedBytes, dead
  std::condition_variable ready;
  // Messages waiting, the first possibly partly written already (`sentOfFirst` bytes).
  std::deque<std::shared_ptr<const Message>> queue;
  std::size_t sentOfFirst = 0;
  std::size_t queuedBytes = 0;
  bool writing = false;  // the writer thread is in send() with the queue's first message
  bool dead = false;
  std::atomic<int> running{2};  // writer + reader
  std::thread writer, reader;
};

namespace {
constexpr std::size_t kQueueBytesLimit = std::size_t(256) << 20;  // images are large

// Marks a client dead (its lock held) and wakes both of its threads.
void killLocked(int fd, bool& dead, const std::string& name, const char* why) {
  if (dead) return;
  dead = true;
  ::shutdown(fd, SHUT_RDWR);
  logLine("viewer %s dropped: %s", name.c_str(), why);
}
}  // namespace

ClientSet::ClientSet(int listenFd, std::size_t queueLimit, std::size_t maxBody, LatencyRecorder& latency, ToUpstream up)
    : listenFd_(listenFd), queueLimit_(queueLimit), maxBody_(maxBody), latency_(latency), up_(std::move(up)) {
  if (::pipe2(wakePipe_, O_CLOEXEC | O_NONBLOCK) != 0) wakePipe_[0] = wakePipe_[1] = -1;
}

ClientSet::~ClientSet() {
  for (int fd : wakePipe_)
    if (fd >= 0) ::close(fd);
}

void ClientSet::kill(Client& c, const char* why) {
  {
    std::lock_guard<std::mutex> lock(c.mutex);
    killLocked(c.fd, c.dead, c.name, why);
  }
  c.ready.notify_all();
}

void ClientSet::writerLoop(Client& c) {
  for (;;) {
    std::shared_ptr<const Message> m;
    std::size_t offset = 0;
    {
      std::unique_lock<std::mutex> lock(c.mutex);
      c.ready.wait(lock, [&] { return c.dead || !c.queue.empty(); });
      if (c.dead) break;
      m = c.queue.front();
      offset = c.sentOfFirst;
      c.writing = true;
    }
    const bool ok = sendAll(c.fd, m->bytes.data() + offset, m->bytes.size() - offset);
    const Clock::time_point done = Clock::now();
    {
      std::lock_guard<std::mutex> lock(c.mutex);
      c.writing = false;
      c.queue.pop_front();
      c.sentOfFirst = 0;
      c.queuedBytes -= m->bytes.size();
    }
    if (!ok) {
      kill(c, "write failed (disconnected)");
      break;
    }
    if (m->timed) latency_.record(m->readAt, done);
  }
  --c.running;
}

void ClientSet::readerLoop(Client& c) {
  for (;;) {
    Message m;
    const ReadStatus s = readMessage(c.fd, m, maxBody_);
    if (s == ReadStatus::Ok) {
      up_(m);
      continue;
    }
    kill(c, s == ReadStatus::Closed ? "disconnected" : "sent a message header claiming an oversized body");
    break;
  }
  --c.running;
}

void ClientSet::broadcast(const std::shared_ptr<const Message>& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& c : clients_) {
    bool wake = false;
    {
      std::lock_guard<std::mutex> cl(c->mutex);
      if (c->dead) continue;
      std::size_t sent = 0;
      if (c->queue.empty() && !c->writing) {
        // Nothing ahead of it: write at once, without waiting (the usual case, and one
        // thread hand-off less). What the socket does not take now is queued.
        const ssize_t n = ::send(c->fd, m->bytes.data(), m->bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
          killLocked(c->fd, c->dead, c->name, "write failed (disconnected)");
          wake = true;
        } else if (n > 0) {
          sent = std::size_t(n);
        }
        if (sent == m->bytes.size() && m->timed) latency_.record(m->readAt, Clock::now());
      }
      if (c->dead || sent == m->bytes.size()) {
        // written whole (or the client is gone)
      } else if (c->queue.size() >= queueLimit_ || c->queuedBytes + m->bytes.size() > kQueueBytesLimit) {
        killLocked(c->fd, c->dead, c->name, "too slow (its queue is full)");
        ++dropped_;
        wake = true;
      } else {
        if (c->queue.empty()) c->sentOfFirst = sent;
        c->queue.push_back(m);
        c->queuedBytes += m->bytes.size();
        wake = true;
      }
    }
    if (wake) c->ready.notify_one();
  }
}

void ClientSet::reap(bool all) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = clients_.begin(); it != clients_.end();) {
    Client& c = **it;
    if (all) kill(c, "serve is stopping");
    if (all || c.running.load() == 0) {
      c.writer.join();
      c.reader.join();
      ::close(c.fd);
      it = clients_.erase(it);
    } else {
      ++it;
    }
  }
}

void ClientSet::stop() {
  stop_ = true;
  if (wakePipe_[1] >= 0) {
    const char b = 1;
    [[maybe_unused]] ssize_t n = ::write(wakePipe_[1], &b, 1);
  }
}

void ClientSet::runAccept() {
  while (!stop_) {
    pollfd p[2] = {{listenFd_, POLLIN, 0}, {wakePipe_[0], POLLIN, 0}};
    const int rc = ::poll(p, wakePipe_[0] >= 0 ? 2 : 1, 200);
    reap(false);
    if (rc <= 0 || !(p[0].revents & POLLIN)) continue;
    const int fd = ::accept4(listenFd_, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    auto c = std::make_shared<Client>();
    c->fd = fd;
    c->name = peerName(fd);
    std::size_t n;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      clients_.push_back(c);
      n = clients_.size();
      Client& ref = *c;
      c->writer = std::thread([this, &ref] { writerLoop(ref); });
      c->reader = std::thread([this, &ref] { readerLoop(ref); });
    }
    logLine("viewer %s connected (%zu connected)", c->name.c_str(), n);
  }
  reap(true);
}

}  // namespace fieldcal::serve
