// Small I/O helpers shared by the readers and writers.
#pragma once

#include <string>
#include <string_view>

namespace fieldcal {

// Reads a whole regular file; throws InputError naming it when it is missing, unreadable,
// larger than maxBytes, or not a regular file (a directory, FIFO, device or socket is
// refused before any byte is read: the open is non-blocking, so a FIFO without a writer
// cannot hang it, and /dev/zero is not read up to the cap).
std::string readFileBytes(const std::string& path, std::size_t maxBytes);

// Writes `content` to a temporary file in the same directory, flushes it to disk and
// renames it over `path`, so a failure leaves any existing file untouched.
// Throws Error on failure (and removes the temporary file). `path` must be a new name or
// an existing regular file: see AtomicFile.
void writeFileAtomically(const std::string& path, std::string_view content);

// Shortest decimal text that parses back to exactly the same double.
std::string formatDouble(double value);
void appendDouble(std::string& out, double value);

// Strict number parse: whole field, finite, no overflow. Returns false on failure.
bool parseDouble(std::string_view text, double& value);
bool parseInt(std::string_view text, long& value);

// Lower-case hex SHA-256 of bytes (FIPS 180-4).
std::string sha256Hex(std::string_view bytes);

// A file written progressively and put in place only by commit(): until then an
// existing file at `path` is untouched; destroying an uncommitted AtomicFile removes
// the temporary.
// The constructor throws Error unless `path` is a new name or an existing regular file:
// a directory, FIFO, device, socket or symbolic link is refused before anything is
// created (a rename would replace the special file, or the link itself, with a new regular
// file; a symlink is refused rather than followed, so the message names the target to give
// instead). commit() checks the path again just before the rename; a file swapped in
// between that check and the rename is the one window left.
// While it exists the temporary's name is registered for removeTemporariesOnSignal().
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(std::string_view data);
  // Flushes the data to disk and closes the temporary; throws Error on a write failure.
  // After it only the rename is left, so a set of files can all be finished first and
  // then committed together (the renames are the only window in which part of the set
  // is new). commit() calls it when it has not been called.
  void finish();
  void commit();  // throws Error on failure
  const std::string& path() const { return path_; }
  bool ok() const { return error_ == 0; }  // false once a write has failed

 private:
  void discard();
  std::string path_, tmp_;
  int fd_ = -1;
  int slot_ = -1;  // in the signal-cleanup table
  int error_ = 0;  // errno of the first failed write
  bool finished_ = false;
};

// For a tool's first step: a closed standard descriptor (`>&-`) gets a placeholder opened
// the wrong way round (/dev/null read-only for 1 and 2, write-only for 0), so writes to it
// fail with EBADF as they would on the closed descriptor, and no file the program opens
// later (an output's temporary, an input, a library's eventfd) lands on 0, 1 or 2 and
// receives the messages or the data.
void occupyClosedStandardDescriptors();

// Flushes and closes stdout, for a tool's last step: 0 when every byte written through
// stdio arrived, else the errno of the failure (ENOSPC for a full disk, EBADF for a closed
// stdout, EPIPE for a reader gone, EIO for a write that failed earlier and whose data stdio
// dropped). The tools turn a failure into exit status 1 with the reason.
int closeStandardOutput();

// Installs handlers for SIGINT, SIGTERM and SIGHUP (each only where the disposition is
// still the default, so an ignored signal stays ignored) that unlink every AtomicFile
// temporary still registered, then die by the same signal (exit status 128 + signal).
// Async-signal-safe: the handler only reads names copied in advance into a fixed table
// and calls unlink(2). A command that installs its own handlers later takes over.
void removeTemporariesOnSignal();

}  // namespace fieldcal
