#include "fieldcal/base/io_util.h"

#include <atomic>
#include <charconv>
#include <csignal>
#include <pthread.h>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "fieldcal/base/errors.h"

namespace fieldcal {

namespace {

// The kind of a non-regular file, for messages ("is a FIFO, not a regular file").
const char* fileKind(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

std::string notRegularMessage(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory, not a file";
  return std::string("is ") + fileKind(mode) + ", not a regular file; only regular files are read";
}

// The temporaries of live AtomicFiles, for the signal handler: fixed storage, so the
// handler never touches memory that the program frees. A slot's state is 0 free, 1 being
// filled or emptied, 2 holding a name.
constexpr int kTempSlots = 32;
constexpr std::size_t kTempNameMax = 4096;
std::atomic<int> gTempState[kTempSlots];
char gTempName[kTempSlots][kTempNameMax];

int registerTemporary(const std::string& name) {
  if (name.size() >= kTempNameMax) return -1;
  for (int i = 0; i < kTempSlots; ++i) {
    int expected = 0;
    if (gTempState[i].compare_exchange_strong(expected, 1)) {
      std::memcpy(gTempName[i], name.c_str(), name.size() + 1);
      gTempState[i].store(2);
      return i;
    }
  }
  return -1;  // table full: this temporary is only removed by the destructor
}

void unregisterTemporary(int slot) {
  if (slot >= 0) gTempState[slot].store(0);
}

extern "C" void onFatalSignal(int sig) {
  for (int i = 0; i < kTempSlots; ++i)
    if (gTempState[i].load() == 2) ::unlink(gTempName[i]);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

void occupyClosedStandardDescriptors() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    const int got = ::open("/dev/null", (fd == 0 ? O_WRONLY : O_RDONLY) | O_NOCTTY);
    if (got >= 0 && got != fd) ::close(got);  // cannot happen: open takes the lowest free
  }
}

int closeStandardOutput() {
  int e = 0;
  const bool hadError = std::ferror(stdout) != 0;
  errno = 0;
  if (std::fflush(stdout) != 0) e = errno ? errno : EIO;
  if (std::fclose(stdout) != 0 && !e) e = errno ? errno : EIO;
  if (!e && hadError) e = EIO;  // an earlier printf failed and its data was dropped
  return e;
}

void removeTemporariesOnSignal() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    if (::sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL) continue;
    struct sigaction sa {};
    sa.sa_handler = onFatalSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    ::sigaction(sig, &sa, nullptr);
  }
}

std::string readFileBytes(const std::string& path, std::size_t maxBytes) {
  // O_NONBLOCK: opening a FIFO without a writer returns at once (a blocking open would
  // wait for ever); the type is then checked on the descriptor itself, before any read.
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    int e = errno;
    struct stat st {};
    // A socket cannot be opened (ENXIO): say what it is rather than "no such device".
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw InputError(path, 0, 0, notRegularMessage(st.st_mode));
    throw InputError(path, 0, 0, std::string("cannot open: ") + std::strerror(e));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    int e = errno;
    ::close(fd);
    throw InputError(path, 0, 0, std::string("cannot open: ") + std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path, 0, 0, notRegularMessage(st.st_mode));
  }
  // Refuse an oversized file before reading any of it (a file that grows while it is
  // read is still bounded by the loop below).
  if (std::uintmax_t(st.st_size) > maxBytes) {
    ::close(fd);
    throw InputError(path, 0, 0,
                     "file is larger than the limit of " + std::to_string(maxBytes) + " bytes");
  }
  int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string out;
  out.reserve(std::size_t(st.st_size));  // no doubling on growth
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

namespace {
// Throws unless `path` is a new name or an existing regular file (see AtomicFile).
void checkReplaceable(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // a new name (or unreachable: mkstemp says)
  if (S_ISREG(st.st_mode)) return;
  if (S_ISDIR(st.st_mode)) throw Error(path + ": is a directory; cannot write a file there");
  if (S_ISLNK(st.st_mode)) {
    std::string target(4096, '\0');
    ssize_t n = ::readlink(path.c_str(), target.data(), target.size());
    target.resize(n > 0 ? std::size_t(n) : 0);
    throw Error(path + ": is a symbolic link" + (target.empty() ? "" : " to " + target) +
                "; refusing to replace it (give the target's own path to write there)");
  }
  throw Error(path + ": is " + fileKind(st.st_mode) +
              ", not a regular file; refusing to replace it (only regular files are written)");
}
}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  std::string dir = ".";
  auto slash = path_.find_last_of('/');
  if (slash != std::string::npos) dir = slash == 0 ? "/" : path_.substr(0, slash);
  checkReplaceable(path_);
  std::string base = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  if (base.empty()) throw Error(path_ + ": names a directory; cannot write a file there");
  std::string tmpl = dir + "/." + base + ".tmp-XXXXXX";
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  // Signals are blocked from the creation to the registration, so that a Ctrl-C cannot
  // fall between them and leave the temporary behind.
  sigset_t all, old;
  sigfillset(&all);
  ::pthread_sigmask(SIG_BLOCK, &all, &old);
  fd_ = ::mkstemp(name.data());
  int e = errno;
  if (fd_ >= 0) {
    tmp_ = name.data();
    slot_ = registerTemporary(tmp_);
  }
  ::pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (fd_ < 0)
    throw Error(path_ + ": cannot create a temporary file in " + dir + ": " + std::strerror(e));
  mode_t um = ::umask(0);
  ::umask(um);
  // Keep the permissions of a file being replaced; new files get the usual 0666 & ~umask.
  struct stat st {};
  mode_t mode = (::stat(path_.c_str(), &st) == 0) ? (st.st_mode & 07777) : (0666 & ~um);
  ::fchmod(fd_, mode);
}

void AtomicFile::discard() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  unregisterTemporary(slot_);
  slot_ = -1;
  tmp_.clear();
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::write(std::string_view data) {
  if (error_ || fd_ < 0) return;
  const char* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    ssize_t put = ::write(fd_, p, left);
    if (put < 0) {
      if (errno == EINTR) continue;
      error_ = errno ? errno : EIO;
      return;
    }
    p += put;
    left -= size_t(put);
  }
}

void AtomicFile::finish() {
  if (finished_) return;
  if (tmp_.empty()) throw Error(path_ + ": already committed");
  int e = error_;
  if (!e && ::fsync(fd_) != 0) e = errno;
  if (::close(fd_) != 0 && !e) e = errno;
  fd_ = -1;
  if (e) {
    discard();
    throw Error(path_ + ": write failed (" + std::strerror(e) + "); the previous file is unchanged");
  }
  finished_ = true;
}

void AtomicFile::commit() {
  finish();
  try {
    checkReplaceable(path_);  // again: it may have changed while the data was written
  } catch (...) {
    discard();
    throw;
  }
  if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
    int e = errno;
    discard();
    throw Error(path_ + ": write failed (" + std::strerror(e) + "); the previous file is unchanged");
  }
  unregisterTemporary(slot_);  // after the rename: a late unlink of the old name is harmless
  slot_ = -1;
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
  // from_chars rejects a leading '+', CSV writers emit it; after it no second sign
  // ("+-1", "++1"; from_chars itself refuses "-+1" and "--1").
  if (*b == '+' && ++b != e && (*b == '+' || *b == '-')) return false;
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
  if (*b == '+' && ++b != e && (*b == '+' || *b == '-')) return false;  // one sign at most
  if (b == e) return false;
  auto res = std::from_chars(b, e, value);
  return res.ec == std::errc() && res.ptr == e;
}

}  // namespace fieldcal
