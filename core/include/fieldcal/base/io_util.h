// Small I/O helpers shared by the readers and writers.
#pragma once

#include <string>
#include <string_view>

namespace fieldcal {

// Reads a whole file; throws InputError (file missing, a directory, unreadable, or
// larger than maxBytes).
std::string readFileBytes(const std::string& path, std::size_t maxBytes);

// Writes `content` to a temporary file in the same directory, flushes it to disk and
// renames it over `path`, so a failure leaves any existing file untouched.
// Throws Error on failure (and removes the temporary file).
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
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(std::string_view data);
  void commit();  // throws Error on failure
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_;
  int fd_ = -1;
  bool failed_ = false;
};

}  // namespace fieldcal
