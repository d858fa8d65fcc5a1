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

// The 58-byte header: version (2 bytes), type name, device name, timestamp (8), body size
// (8), CRC-64 of the body (8), big-endian (igtl_header; wire.cpp checks the offsets).
inline constexpr std::size_t kHeaderSize = 58;  // IGTL_HEADER_SIZE
inline constexpr std::size_t kTypeNameSize = 12;
inline constexpr std::size_t kDeviceNameSize = 20;
inline constexpr std::size_t kTypeNameOffset = 2;
inline constexpr std::size_t kDeviceNameOffset = kTypeNameOffset + kTypeNameSize;     // 14
inline constexpr std::size_t kTimestampOffset = kDeviceNameOffset + kDeviceNameSize;  // 34
inline constexpr std::size_t kCrcOffset = kTimestampOffset + 8 + 8;                   // 50

// Version 2 of the header (OpenIGTLink 3): the body starts with an extended header of at
// least 12 bytes (its size (2), the metadata header's size (2), the metadata's size (4),
// a message id (4)); the metadata header and the metadata follow the content.
inline constexpr std::size_t kExtendedHeaderMinSize = 12;

// The bodies serve corrects (content part, big-endian float32).
// TRANSFORM: 12 float32, the rotation column-major, then the translation.
inline constexpr std::size_t kTransformSize = 48;  // IGTL_TRANSFORM_SIZE
// POSITION: x, y, z; then the quaternion's ox, oy, oz; then its w (IGTL_POSITION_MESSAGE_*).
inline constexpr std::size_t kPositionOnlySize = 12;   // the position alone
inline constexpr std::size_t kPositionQuat3Size = 24;  // w implied (>= 0)
inline constexpr std::size_t kPositionSize = 28;       // the default: all seven
// TDATA: elements of a name (kDeviceNameSize bytes), a type byte, a reserved byte, then a
// TRANSFORM's 12 float32 (igtl_tdata_element).
inline constexpr std::size_t kTdataElementSize = 70;  // IGTL_TDATA_ELEMENT_SIZE
inline constexpr std::size_t kTdataMatrixOffset = kDeviceNameSize + 2;  // 22

// The header of a message, decoded.
struct Header {
  std::uint16_t version = 0;
  std::string type;    // "TRANSFORM", ... (without trailing NULs)
  std::string device;  // device name (without trailing NULs)
  std::uint64_t timestamp = 0;
  std::uint64_t bodySize = 0;
  std::uint64_t crc = 0;
};

// A message as read from a socket: header + body bytes, its header decoded once
// (readMessage; as it arrived: correcting may rename the device in `bytes`), and when its
// last byte was read.
struct Message {
  std::string bytes;
  Header header;  // default for messages serve makes itself
  Clock::time_point readAt{};
  bool timed = true;  // false for messages serve makes itself (STATUS flags)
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
