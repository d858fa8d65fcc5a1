// Which peer format a file is, from its content alone (the extension is not trusted), and
// how an input file is read: regular files only, size-capped, text only.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fieldcal/base/errors.h"
#include "fieldcal/import/import.h"
#include "fieldcal/import/text_util.h"

namespace fieldcal::import {

const char* formatName(Format format) {
  switch (format) {
    case Format::VrJuggler: return "vrjuggler";
    case Format::Covise: return "covise";
    case Format::Fcsv: return "fcsv";
  }
  return "?";
}

std::optional<Format> parseFormat(std::string_view text) {
  for (Format f : {Format::VrJuggler, Format::Covise, Format::Fcsv})
    if (text == formatName(f)) return f;
  return std::nullopt;
}

std::optional<Format> detectFormat(std::string_view text) {
  for (const TextLine& line : splitLines(text)) {
    const std::string_view t = trimBlanks(line.text);
    if (t.empty()) continue;
    if (t.front() == '<') return Format::VrJuggler;  // XML: the parser checks the root
    if (t.rfind("# Markups fiducial file version", 0) == 0) return Format::Fcsv;
    if (t.front() == '%') continue;  // a calib.asc comment
    if (t.front() == '#') {
      // Slicer writes the version line first; a '#' comment before it is still fcsv only
      // when the version line follows, so keep looking.
      continue;
    }
    const auto tokens = splitBlanks(t);
    const std::string first = lowerCase(tokens.front().text);
    if (first == "dim" || first == "min" || first == "max") return Format::Covise;
    return std::nullopt;  // the first statement is none of them
  }
  return std::nullopt;
}

std::string detectionHint() {
  return "not a table this build imports: looked for an XML document (root <CalibrationTable>: "
         "vrjuggler), a first statement DIM, MIN or MAX after '%' comments (COVISE calib.asc: "
         "covise) and a '# Markups fiducial file version = ' line (3D Slicer markups: fcsv); "
         "name the format with --format if the file is one of these";
}

std::string readImportFile(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw InputError(path, 0, 0, "is a directory, not a file");
    throw InputError(path, 0, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    throw InputError(path, 0, 0, std::string("cannot read: ") + std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    if (S_ISDIR(st.st_mode)) throw InputError(path, 0, 0, "is a directory, not a file");
    if (S_ISFIFO(st.st_mode))
      throw InputError(path, 0, 0, "is a FIFO (named pipe), not a file: give a regular file");
    throw InputError(path, 0, 0, "is not a regular file (a device or socket)");
  }
  if (std::uintmax_t(st.st_size) > kMaxImportBytes) {
    ::close(fd);
    throw InputError(path, 0, 0,
                     "file is larger than the limit of " + std::to_string(kMaxImportBytes) +
                         " bytes (256 MiB)");
  }
  std::string out;
  out.reserve(std::size_t(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR || errno == EAGAIN) continue;
      const int e = errno;
      ::close(fd);
      throw InputError(path, 0, 0, std::string("read failed: ") + std::strerror(e));
    }
    if (got == 0) break;
    if (out.size() + std::size_t(got) > kMaxImportBytes) {  // grew while being read
      ::close(fd);
      throw InputError(path, 0, 0,
                       "file is larger than the limit of " + std::to_string(kMaxImportBytes) +
                           " bytes (256 MiB)");
    }
    out.append(buf, std::size_t(got));
  }
  ::close(fd);
  if (out.empty()) throw InputError(path, 0, 0, "file is empty");
  const auto nul = out.find('\0');
  if (nul != std::string::npos) {
    const long line = 1 + long(std::count(out.begin(), out.begin() + long(nul), '\n'));
    throw InputError(path, line, 0, "binary data (NUL byte): not a text table");
  }
  return out;
}

}  // namespace fieldcal::import
