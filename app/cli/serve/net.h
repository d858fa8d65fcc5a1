// Sockets and logging for serve: plain POSIX TCP (writes with MSG_NOSIGNAL, so a vanished
// peer is an error, never a SIGPIPE), message framing, and the timestamped log on stderr.
#pragma once

#include <cstddef>
#include <string>

#include "wire.h"

namespace fieldcal::serve {

// One log line on stderr: "2026-01-02T03:04:05.678Z fieldcal-cli serve: ..." (UTC).
void logLine(const char* format, ...) __attribute__((format(printf, 1, 2)));

struct HostPort {
  std::string host;
  int port = 0;
};
// "HOST:PORT" (port 1..65535; [v6addr]:PORT too). Throws UsageError naming `option`.
HostPort parseHostPort(const std::string& option, const std::string& text);
// A port number 0..65535 (0: any free port). Throws UsageError naming `option`.
int parsePort(const std::string& option, const std::string& text);

// A listening socket on all interfaces; throws std::runtime_error ("port N is in use").
int listenOn(int port);
int boundPort(int fd);
// Connects with a timeout; -1 with `error` set on failure.
int connectTo(const HostPort& to, int timeoutMs, std::string& error);

bool sendAll(int fd, const void* data, std::size_t size);
bool recvAll(int fd, void* data, std::size_t size);

enum class ReadStatus { Ok, Closed, TooLarge };
// Reads one message (header, then body of the header's size), with its header decoded
// into out.header: the one parse of a message's header in serve. Closed: EOF or an error
// (shutdown() from another thread ends it too); TooLarge: the header claims a body over
// `maxBody` (the stream cannot be trusted after it).
ReadStatus readMessage(int fd, Message& out, std::size_t maxBody);

std::string peerName(int fd);

}  // namespace fieldcal::serve
