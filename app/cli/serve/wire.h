// The OpenIGTLink wire format as serve needs it: the 58-byte header, the body's CRC-64,
// big-endian float32 fields, and a STATUS message built with the library. A message is
// kept as the bytes it arrived as (header + body), so whatever serve does not correct is
// forwarded exactly as received.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace fieldcal::serve {

using Clock = std::chrono::steady_clock;

inline constexpr std::size_t kHeaderSize = 58;   // IGTL_HEADER_SIZE
inline constexpr std::size_t kDeviceNameSize = 20;
inline constexpr std::size_t kTypeNameSize = 12;
inline constexpr std::size_t kCrcOffset = 50;    // version 2 + type 12 + name 20 + time 8 + size 8

// A message as read from a socket: header + body bytes, and when its last byte was read.
struct Message {
  std::string bytes;
  Clock::time_point readAt{};
  bool timed = true;  // false for messages serve makes itself (STATUS flags)
};

struct Header {
  std::uint16_t version = 0;
  std::string type;    // "TRANSFORM", ... (without trailing NULs)
  std::string device;  // device name (without trailing NULs)
  std::uint64_t timestamp = 0;
  std::uint64_t bodySize = 0;
  std::uint64_t crc = 0;
};

// Decodes the first kHeaderSize bytes (igtl_header_convert_byte_order).
Header parseHeader(const unsigned char* raw);
// CRC-64 of a body as OpenIGTLink computes it (crc64 from 0).
std::uint64_t bodyCrc(const unsigned char* body, std::size_t size);
// Recomputes the CRC field of a whole message (header + body) after its body changed.
void refreshCrc(std::string& message);
// Writes `name` into a NUL-padded field of `size` bytes (truncated to fit).
void putName(unsigned char* field, std::size_t size, const std::string& name);
// A NUL-padded name field as text.
std::string getName(const unsigned char* field, std::size_t size);

float getFloat(const unsigned char* p);  // big-endian float32
void putFloat(unsigned char* p, float v);

// A STATUS message (built and packed with igtl::StatusMessage).
std::string statusMessage(const std::string& device, std::uint64_t timestamp, int code,
                          const std::string& errorName, const std::string& text);

}  // namespace fieldcal::serve
