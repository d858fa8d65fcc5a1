#include "fieldcal/base/io_util.h"

#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "fieldcal/base/errors.h"

namespace fieldcal {

std::string readFileBytes(const std::string& path, std::size_t maxBytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    throw InputError(path, 0, 0, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw InputError(path, 0, 0, "is a directory, not a file");
  // Refuse an oversized regular file before reading any of it (pipes and devices are
  // still bounded by the loop below).
  if (S_ISREG(st.st_mode) && std::uintmax_t(st.st_size) > maxBytes)
    throw InputError(path, 0, 0,
                     "file is larger than the limit of " + std::to_string(maxBytes) + " bytes");
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, 0, std::string("cannot open: ") + std::strerror(errno));
  std::string out;
  if (S_ISREG(st.st_mode)) out.reserve(std::size_t(st.st_size));  // no doubling on growth
  char buf[1 << 16];
  for (;;) {
    ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR) continue;
      int e = errno;
      ::close(fd);
      throw InputError(path, 0, 0, std::string("read failed: ") + std::strerror(e));
    }
    if (got == 0) break;
    if (out.size() + size_t(got) > maxBytes) {
      ::close(fd);
      throw InputError(path, 0, 0,
                       "file is larger than the limit of " + std::to_string(maxBytes) + " bytes");
    }
    out.append(buf, size_t(got));
  }
  ::close(fd);
  return out;
}

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  std::string dir = ".";
  auto slash = path_.find_last_of('/');
  if (slash != std::string::npos) dir = slash == 0 ? "/" : path_.substr(0, slash);
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Error(path_ + ": is a directory; cannot write a file there");
  std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  std::string tmpl = dir + "/." + base + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  fd_ = ::mkstemp(name.data());
  if (fd_ < 0)
    throw Error(path_ + ": cannot create a temporary file in " + dir + ": " + std::strerror(errno));
  tmp_ = name.data();
  mode_t um = ::umask(0);
  ::umask(um);
  // Keep the permissions of a file being replaced; new files get the usual 0666 & ~umask.
  mode_t mode = (::stat(path_.c_str(), &st) == 0) ? (st.st_mode & 07777) : (0666 & ~um);
  ::fchmod(fd_, mode);
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

void AtomicFile::write(std::string_view data) {
  if (failed_ || fd_ < 0) return;
  const char* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    ssize_t put = ::write(fd_, p, left);
    if (put < 0) {
      if (errno == EINTR) continue;
      failed_ = true;
      return;
    }
    p += put;
    left -= size_t(put);
  }
}

void AtomicFile::commit() {
  if (fd_ < 0) throw Error(path_ + ": already committed");
  int e = 0;
  if (failed_) e = errno ? errno : EIO;
  if (!e && ::fsync(fd_) != 0) e = errno;
  if (::close(fd_) != 0 && !e) e = errno;
  fd_ = -1;
  if (!e && ::rename(tmp_.c_str(), path_.c_str()) != 0) e = errno;
  if (e) {
    ::unlink(tmp_.c_str());
    tmp_.clear();
    throw Error(path_ + ": write failed (" + std::strerror(e) + "); the previous file is unchanged");
  }
  tmp_.clear();
}

void writeFileAtomically(const std::string& path, std::string_view content) {
  AtomicFile f(path);
  f.write(content);
  f.commit();
}

void appendDouble(std::string& out, double value) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, res.ptr);
}

std::string formatDouble(double value) {
  std::string s;
  appendDouble(s, value);
  return s;
}

bool parseDouble(std::string_view text, double& value) {
  if (text.empty()) return false;
  const char* b = text.data();
  const char* e = b + text.size();
  if (*b == '+') ++b;  // from_chars rejects a leading '+', CSV writers emit it
  if (b == e) return false;
  // from_chars accepts "inf"/"nan": such values are rejected explicitly below.
  auto res = std::from_chars(b, e, value);
  if (res.ec != std::errc() || res.ptr != e) return false;
  return std::isfinite(value);
}

bool parseInt(std::string_view text, long& value) {
  if (text.empty()) return false;
  const char* b = text.data();
  const char* e = b + text.size();
  if (*b == '+') ++b;
  auto res = std::from_chars(b, e, value);
  return res.ec == std::errc() && res.ptr == e;
}

}  // namespace fieldcal
