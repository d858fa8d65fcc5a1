// Test doubles written with the OpenIGTLink library: a fake tracker server (what
// PlusServer is to serve) and a fake viewer (what Slicer's OpenIGTLinkIF is), plus
// helpers to build messages with the library's classes and to run fieldcal-cli.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <igtlClientSocket.h>
#include <igtlMessageBase.h>
#include <igtlServerSocket.h>

namespace serve_test {

using Clock = std::chrono::steady_clock;

// A message as bytes (header + body), with when it was received.
struct Raw {
  std::string bytes;
  Clock::time_point at{};
  std::string type() const;
  std::string device() const;
  std::uint64_t timestamp() const;
  bool crcOk() const;
};

// Packs a message built with the library.
std::string packed(igtl::MessageBase* m);
// Messages as the library builds them. `q` is w,x,y,z; positions as given.
std::string transformMessage(const std::string& device, std::uint32_t sec, std::uint32_t frac,
                             const double p[3], const double q[4]);
std::string positionMessage(const std::string& device, std::uint32_t sec, std::uint32_t frac,
                            const double p[3], const double q[4], bool withQuaternion);
struct Tool {
  std::string name;
  double p[3];
  double q[4];
};
std::string tdataMessage(const std::string& device, std::uint32_t sec, std::uint32_t frac,
                         const std::vector<Tool>& tools);

// What the library decodes from a received message (CRC checked).
struct Pose {
  std::string device;
  float matrix[12];  // TRANSFORM / a TDATA element: R column-major, then t
  float pos[3];      // POSITION
  float quat[4];     // POSITION: x,y,z,w as on the wire
};
bool decodeTransform(const Raw& r, float m[12]);
bool decodePosition(const Raw& r, float pos[3], float quatXYZW[4]);
bool decodeTdata(const Raw& r, std::vector<std::pair<std::string, std::vector<float>>>& elements);

// The fake tracker: an igtl::ServerSocket on a port; sends to every connected client;
// optionally keeps what the clients send.
class FakeTracker {
 public:
  // port 0: a free port (port() says which).
  explicit FakeTracker(int port = 0, bool readClients = false);
  ~FakeTracker();
  int port() const { return port_; }
  // Waits until `n` clients are connected.
  bool waitClients(std::size_t n, std::chrono::milliseconds timeout);
  // Sends bytes to every client; returns how many got them.
  std::size_t send(const std::string& bytes);
  // Closes every connection and the listening socket.
  void stop();
  // What clients sent (with readClients).
  std::vector<Raw> received();
  bool waitReceived(std::size_t n, std::chrono::milliseconds timeout);

 private:
  void acceptLoop();
  int port_ = 0;
  bool readClients_;
  igtl::ServerSocket::Pointer server_;
  std::atomic<bool> stop_{false};
  std::thread acceptThread_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<igtl::ClientSocket::Pointer> clients_;
  std::vector<std::thread> readers_;
  std::vector<Raw> received_;
};

// The fake viewer: an igtl::ClientSocket; a thread keeps every message received until
// the connection ends.
class FakeViewer {
 public:
  FakeViewer(int port, bool readInThread = true);
  ~FakeViewer();
  bool connected() const { return connected_; }
  bool waitCount(std::size_t n, std::chrono::milliseconds timeout);
  std::vector<Raw> messages();
  std::size_t count();
  bool send(const std::string& bytes);
  // Reads one message in the caller's thread (without readInThread).
  bool readOne(Raw& out);
  // Closes the socket at once (what a crashing viewer does).
  void closeAbruptly();
  // Waits for the reader thread to end (after serve closed the connection).
  void join();

 private:
  void readLoop();
  igtl::ClientSocket::Pointer socket_;
  bool connected_ = false;
  std::thread reader_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<Raw> messages_;
};

// fieldcal-cli serve as a child process with its stderr in a file.
class ServeProcess {
 public:
  ServeProcess(const std::string& cli, const std::vector<std::string>& args, const std::string& logFile);
  ~ServeProcess();
  // The port from "listening on port N" (waits up to 10 s); -1 if it never came.
  int port() const { return port_; }
  std::string log() const;
  // Waits until the log contains `text` (count-th occurrence).
  bool waitLog(const std::string& text, std::chrono::milliseconds timeout, int count = 1) const;
  // SIGTERM and wait: the exit code (or -signal).
  int stop();

 private:
  std::string logFile_;
  int pid_ = -1;
  int port_ = -1;
};

// Runs a command (argv) with stdout/stderr to files; the exit code.
int run(const std::vector<std::string>& argv, const std::string& out = "/dev/null",
        const std::string& err = "/dev/null");
std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);
int occurrences(const std::string& text, const std::string& what);

}  // namespace serve_test
