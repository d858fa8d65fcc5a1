#include "igtl_fakes.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

#include <Eigen/Geometry>
#include <igtlMessageHeader.h>
#include <igtlPositionMessage.h>
#include <igtlTrackingDataMessage.h>
#include <igtlTransformMessage.h>
#include <igtl_header.h>
#include <igtl_util.h>

namespace serve_test {

namespace {
std::uint64_t be64(const char* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | static_cast<unsigned char>(p[i]);
  return v;
}
std::string field(const char* p, std::size_t n) {
  std::size_t k = 0;
  while (k < n && p[k]) ++k;
  return std::string(p, k);
}
void toMatrix(const double p[3], const double q[4], igtl::Matrix4x4& m) {
  const Eigen::Matrix3d R = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  igtl::IdentityMatrix(m);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m[r][c] = float(R(r, c));
    m[r][3] = float(p[r]);
  }
}
igtl::MessageHeader::Pointer headerOf(const Raw& r) {
  igtl::MessageHeader::Pointer h = igtl::MessageHeader::New();
  h->InitPack();
  std::memcpy(h->GetPackPointer(), r.bytes.data(), IGTL_HEADER_SIZE);
  h->Unpack();
  return h;
}
template <class M>
bool unpackBody(const Raw& r, M& msg) {
  msg->SetMessageHeader(headerOf(r));
  msg->AllocatePack();
  if (std::size_t(msg->GetPackBodySize()) != r.bytes.size() - IGTL_HEADER_SIZE) return false;
  std::memcpy(msg->GetPackBodyPointer(), r.bytes.data() + IGTL_HEADER_SIZE, r.bytes.size() - IGTL_HEADER_SIZE);
  return (msg->Unpack(1) & igtl::MessageHeader::UNPACK_BODY) != 0;
}
}  // namespace

std::string Raw::type() const { return field(bytes.data() + 2, 12); }
std::string Raw::device() const { return field(bytes.data() + 14, 20); }
std::uint64_t Raw::timestamp() const { return be64(bytes.data() + 34); }
bool Raw::crcOk() const {
  auto* body = reinterpret_cast<unsigned char*>(const_cast<char*>(bytes.data())) + IGTL_HEADER_SIZE;
  return crc64(body, bytes.size() - IGTL_HEADER_SIZE, 0ULL) == be64(bytes.data() + 50);
}

std::string packed(igtl::MessageBase* m) {
  m->Pack();
  return std::string(static_cast<const char*>(m->GetPackPointer()), std::size_t(m->GetPackSize()));
}

std::string transformMessage(const std::string& device, std::uint32_t sec, std::uint32_t frac, const double p[3],
                             const double q[4]) {
  igtl::TransformMessage::Pointer m = igtl::TransformMessage::New();
  m->SetDeviceName(device.c_str());
  m->SetTimeStamp(sec, frac);
  igtl::Matrix4x4 mat;
  toMatrix(p, q, mat);
  m->SetMatrix(mat);
  return packed(m.GetPointer());
}

std::string positionMessage(const std::string& device, std::uint32_t sec, std::uint32_t frac, const double p[3],
                            const double q[4], bool withQuaternion) {
  igtl::PositionMessage::Pointer m = igtl::PositionMessage::New();
  m->SetDeviceName(device.c_str());
  m->SetTimeStamp(sec, frac);
  m->SetPackType(withQuaternion ? igtl::PositionMessage::ALL : igtl::PositionMessage::POSITION_ONLY);
  m->SetPosition(float(p[0]), float(p[1]), float(p[2]));
  m->SetQuaternion(float(q[1]), float(q[2]), float(q[3]), float(q[0]));
  return packed(m.GetPointer());
}

std::string tdataMessage(const std::string& device, std::uint32_t sec, std::uint32_t frac,
                         const std::vector<Tool>& tools) {
  igtl::TrackingDataMessage::Pointer m = igtl::TrackingDataMessage::New();
  m->SetDeviceName(device.c_str());
  m->SetTimeStamp(sec, frac);
  for (const Tool& t : tools) {
    igtl::TrackingDataElement::Pointer e = igtl::TrackingDataElement::New();
    e->SetName(t.name.c_str());
    e->SetType(igtl::TrackingDataElement::TYPE_6D);
    igtl::Matrix4x4 mat;
    toMatrix(t.p, t.q, mat);
    e->SetMatrix(mat);
    m->AddTrackingDataElement(e);
  }
  return packed(m.GetPointer());
}

bool decodeTransform(const Raw& r, float m[12]) {
  igtl::TransformMessage::Pointer msg = igtl::TransformMessage::New();
  if (!unpackBody(r, msg)) return false;
  igtl::Matrix4x4 mat;
  msg->GetMatrix(mat);
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < 3; ++k) m[3 * c + k] = mat[k][c];
  for (int k = 0; k < 3; ++k) m[9 + k] = mat[k][3];
  return true;
}

bool decodePosition(const Raw& r, float pos[3], float quat[4]) {
  igtl::PositionMessage::Pointer msg = igtl::PositionMessage::New();
  if (!unpackBody(r, msg)) return false;
  msg->GetPosition(pos);
  msg->GetQuaternion(quat);
  return true;
}

bool decodeTdata(const Raw& r, std::vector<std::pair<std::string, std::vector<float>>>& elements) {
  igtl::TrackingDataMessage::Pointer msg = igtl::TrackingDataMessage::New();
  if (!unpackBody(r, msg)) return false;
  elements.clear();
  for (int i = 0; i < msg->GetNumberOfTrackingDataElements(); ++i) {
    igtl::TrackingDataElement::Pointer e;
    msg->GetTrackingDataElement(i, e);
    igtl::Matrix4x4 mat;
    e->GetMatrix(mat);
    std::vector<float> m(12);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) m[std::size_t(3 * c + k)] = mat[k][c];
    for (int k = 0; k < 3; ++k) m[std::size_t(9 + k)] = mat[k][3];
    elements.emplace_back(e->GetName(), m);
  }
  return true;
}

// --- receiving whole messages with the library's socket -------------------------------
namespace {
// The descriptor inside an igtl::Socket (protected there), to shutdown() a connection a
// reader thread is blocked on, and to close one abruptly.
struct SocketAccess : igtl::Socket {
  static int& fd(igtl::Socket* s) { return s->*(&SocketAccess::m_SocketDescriptor); }
};
void shutdownSocket(igtl::Socket* s) {
  const int fd = SocketAccess::fd(s);
  if (fd >= 0) ::shutdown(fd, SHUT_RDWR);
}
// Closes with a reset (no TIME_WAIT left on this side, so the port can be listened on again
// at once), as when a tracker server is killed.
void resetSocket(igtl::Socket* s) {
  const int fd = SocketAccess::fd(s);
  if (fd < 0) return;
  linger l{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
  ::close(fd);  // not CloseSocket: that shuts down first (a FIN, then TIME_WAIT here)
  SocketAccess::fd(s) = -1;
}
bool receiveRaw(igtl::Socket* s, Raw& out) {
  char header[IGTL_HEADER_SIZE];
  if (s->Receive(header, IGTL_HEADER_SIZE) != IGTL_HEADER_SIZE) return false;
  const std::uint64_t size = be64(header + 42);
  if (size > (std::uint64_t(1) << 30)) return false;
  out.bytes.assign(header, IGTL_HEADER_SIZE);
  out.bytes.resize(IGTL_HEADER_SIZE + size);
  if (size > 0 && std::uint64_t(s->Receive(&out.bytes[IGTL_HEADER_SIZE], int(size))) != size) return false;
  out.at = Clock::now();
  return true;
}
}  // namespace

FakeTracker::FakeTracker(int port, bool readClients) : readClients_(readClients) {
  server_ = igtl::ServerSocket::New();
  if (server_->CreateServer(port) != 0) throw std::runtime_error("fake tracker: cannot listen on " + std::to_string(port));
  port_ = server_->GetServerPort();
  acceptThread_ = std::thread([this] { acceptLoop(); });
}

FakeTracker::~FakeTracker() { stop(); }

void FakeTracker::acceptLoop() {
  while (!stop_) {
    igtl::ClientSocket::Pointer c = server_->WaitForConnection(50);
    if (c.IsNull()) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) {
      c->CloseSocket();
      break;
    }
    clients_.push_back(c);
    if (readClients_) {
      igtl::ClientSocket* s = c.GetPointer();
      readers_.emplace_back([this, s] {
        Raw r;
        while (receiveRaw(s, r)) {
          std::lock_guard<std::mutex> l(mutex_);
          received_.push_back(r);
          changed_.notify_all();
        }
      });
    }
    changed_.notify_all();
  }
}

bool FakeTracker::waitClients(std::size_t n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return clients_.size() >= n; });
}

std::size_t FakeTracker::send(const std::string& bytes) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (auto& c : clients_)
    if (c->GetConnected() && c->Send(bytes.data(), int(bytes.size())) == 1) ++n;
  return n;
}

void FakeTracker::stop() {
  if (stop_.exchange(true)) return;
  if (acceptThread_.joinable()) acceptThread_.join();
  if (readClients_) {  // wake the readers (they take mutex_), then close
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto& c : clients_) shutdownSocket(c.GetPointer());
    }
    for (auto& t : readers_)
      if (t.joinable()) t.join();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& c : clients_) resetSocket(c.GetPointer());
  server_->CloseSocket();
}

std::vector<Raw> FakeTracker::received() {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

bool FakeTracker::waitReceived(std::size_t n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return received_.size() >= n; });
}

FakeViewer::FakeViewer(int port, bool readInThread) {
  socket_ = igtl::ClientSocket::New();
  connected_ = socket_->ConnectToServer("127.0.0.1", port) == 0;
  if (connected_ && readInThread) reader_ = std::thread([this] { readLoop(); });
}

FakeViewer::~FakeViewer() {
  shutdownSocket(socket_.GetPointer());
  join();
  socket_->CloseSocket();
}

void FakeViewer::readLoop() {
  Raw r;
  while (receiveRaw(socket_.GetPointer(), r)) {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.push_back(r);
    changed_.notify_all();
  }
}

bool FakeViewer::readOne(Raw& out) { return receiveRaw(socket_.GetPointer(), out); }

bool FakeViewer::waitCount(std::size_t n, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return messages_.size() >= n; });
}

std::vector<Raw> FakeViewer::messages() {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_;
}

std::size_t FakeViewer::count() {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_.size();
}

bool FakeViewer::send(const std::string& bytes) { return socket_->Send(bytes.data(), int(bytes.size())) == 1; }

void FakeViewer::closeAbruptly() { resetSocket(socket_.GetPointer()); }

void FakeViewer::join() {
  if (reader_.joinable()) reader_.join();
}

// --- processes --------------------------------------------------------------------------
int run(const std::vector<std::string>& argv, const std::string& out, const std::string& err) {
  // Everything the child needs is prepared before fork (other threads may hold locks).
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o >= 0) ::dup2(o, 1);
    if (e >= 0) ::dup2(e, 2);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

ServeProcess::ServeProcess(const std::string& cli, const std::vector<std::string>& args, const std::string& logFile)
    : logFile_(logFile) {
  writeText(logFile_, "");
  std::string sub = "serve";
  std::vector<char*> a;  // prepared before fork (other threads may hold locks)
  a.push_back(const_cast<char*>(cli.c_str()));
  a.push_back(sub.data());
  for (const auto& s : args) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ == 0) {
    int e = ::open(logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (e >= 0) ::dup2(e, 2);
    ::execv(a[0], a.data());
    ::_exit(127);
  }
  const std::regex re("listening on port ([0-9]+)");
  for (int i = 0; i < 1000 && port_ < 0; ++i) {
    std::smatch m;
    const std::string text = log();
    if (std::regex_search(text, m, re)) port_ = std::stoi(m[1]);
    else if (::waitpid(pid_, nullptr, WNOHANG) == pid_) {
      pid_ = -1;
      break;
    } else
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

ServeProcess::~ServeProcess() {
  if (pid_ > 0) stop();
}

std::string ServeProcess::log() const { return readText(logFile_); }

bool ServeProcess::waitLog(const std::string& text, std::chrono::milliseconds timeout, int count) const {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (occurrences(log(), text) >= count) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return occurrences(log(), text) >= count;
}

int ServeProcess::stop() {
  if (pid_ <= 0) return -1000;
  ::kill(pid_, SIGTERM);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

}  // namespace serve_test
