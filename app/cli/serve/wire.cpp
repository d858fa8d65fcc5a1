#include "wire.h"

#include <cstddef>
#include <cstring>

#include <igtlStatusMessage.h>
#include <igtl_header.h>
#include <igtl_position.h>
#include <igtl_tdata.h>
#include <igtl_transform.h>
#include <igtl_util.h>

namespace fieldcal::serve {

// wire.h's layout is the library's.
static_assert(sizeof(igtl_header) == kHeaderSize, "packed OpenIGTLink header");
static_assert(offsetof(igtl_header, name) == kTypeNameOffset && sizeof(igtl_header::name) == kTypeNameSize);
static_assert(offsetof(igtl_header, device_name) == kDeviceNameOffset &&
              sizeof(igtl_header::device_name) == kDeviceNameSize);
static_assert(offsetof(igtl_header, timestamp) == kTimestampOffset);
static_assert(offsetof(igtl_header, crc) == kCrcOffset);
static_assert(IGTL_TRANSFORM_SIZE == kTransformSize);
static_assert(IGTL_POSITION_MESSAGE_POSITON_ONLY_SIZE == kPositionOnlySize &&
              IGTL_POSITION_MESSAGE_WITH_QUATERNION3_SIZE == kPositionQuat3Size &&
              IGTL_POSITION_MESSAGE_DEFAULT_SIZE == kPositionSize);
static_assert(sizeof(igtl_tdata_element) == kTdataElementSize && IGTL_TDATA_ELEMENT_SIZE == kTdataElementSize);
static_assert(offsetof(igtl_tdata_element, transform) == kTdataMatrixOffset && IGTL_TDATA_LEN_NAME == kDeviceNameSize);

namespace {
// Writes v big-endian into the 8 bytes at p.
void putUint64(unsigned char* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (56 - 8 * i));
}
}  // namespace

Header parseHeader(const unsigned char* raw) {
  igtl_header h;
  std::memcpy(&h, raw, kHeaderSize);
  igtl_header_convert_byte_order(&h);
  Header out;
  out.version = h.version;
  out.type = getName(reinterpret_cast<const unsigned char*>(h.name), kTypeNameSize);
  out.device = getName(reinterpret_cast<const unsigned char*>(h.device_name), kDeviceNameSize);
  out.timestamp = h.timestamp;
  out.bodySize = h.body_size;
  out.crc = h.crc;
  return out;
}

std::uint64_t bodyCrc(const unsigned char* body, std::size_t size) {
  // crc64 takes a non-const pointer but only reads.
  return crc64(const_cast<unsigned char*>(body), igtl_uint64(size), 0ULL);
}

void refreshCrc(std::string& message) {
  auto* raw = reinterpret_cast<unsigned char*>(message.data());
  putUint64(raw + kCrcOffset, bodyCrc(raw + kHeaderSize, message.size() - kHeaderSize));
}

void putName(unsigned char* field, std::size_t size, const std::string& name) {
  std::memset(field, 0, size);
  std::memcpy(field, name.data(), name.size() < size ? name.size() : size);
}

std::string getName(const unsigned char* field, std::size_t size) {
  std::size_t n = 0;
  while (n < size && field[n] != 0) ++n;
  return std::string(reinterpret_cast<const char*>(field), n);
}

float getFloat(const unsigned char* p) {
  std::uint32_t u = (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | p[3];
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

void putFloat(unsigned char* p, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  p[0] = static_cast<unsigned char>(u >> 24);
  p[1] = static_cast<unsigned char>(u >> 16);
  p[2] = static_cast<unsigned char>(u >> 8);
  p[3] = static_cast<unsigned char>(u);
}

std::string statusMessage(const std::string& device, std::uint64_t timestamp, int code,
                          const std::string& errorName, const std::string& text) {
  igtl::StatusMessage::Pointer msg = igtl::StatusMessage::New();
  msg->SetDeviceName(device.c_str());
  msg->SetCode(code);
  msg->SetSubCode(0);
  msg->SetErrorName(errorName.c_str());
  msg->SetStatusString(text.c_str());
  msg->Pack();
  std::string bytes(static_cast<const char*>(msg->GetPackPointer()), std::size_t(msg->GetPackSize()));
  // The same timestamp as the pose that caused it (set in the header, then the CRC is
  // unchanged: it covers the body only).
  auto* raw = reinterpret_cast<unsigned char*>(bytes.data());
  putUint64(raw + kTimestampOffset, timestamp);
  return bytes;
}

}  // namespace fieldcal::serve
