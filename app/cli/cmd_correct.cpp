// fieldcal-cli correct: applies a calibration to a CSV of readings (file or stream).
#include <cerrno>
#include <optional>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_common.h"
#include "commands.h"
#include "correct_stream.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli correct CAL.json [IN.csv|-] [-o OUT.csv] [options]\n"
    "\n"
    "Corrects the x,y,z columns of a CSV table (other columns pass through unchanged, in\n"
    "order). Reads stdin when IN is '-' or absent, and streams: each line is written as soon\n"
    "as it is read. A '# units: X' comment before the header declares the input's units\n"
    "(default: the calibration's); output is in the same units as the input.\n"
    "\n"
    "options:\n"
    "  -o, --output OUT.csv   write here (atomically: on failure an existing file is kept)\n"
    "  --on-error stop|skip   on a bad data line: stop with an error (default), or report it\n"
    "                         on stderr and leave it out\n"
    "  --threads T            threads for large inputs (default 0 = all cores)\n"
    "  --quality              append columns outside (distance beyond the snapshot's convex\n"
    "                         hull, input units), jacobian_det (of the correction) and fold\n"
    "                         (1 where the map is not one-to-one: det <= 0.2 or >= 5)\n";

}  // namespace

int cmdCorrect(int argc, char** argv) {
  return guarded("fieldcal-cli correct", kUsage, [&]() -> int {
    std::vector<std::string> pos;
    OptionText output, onError, threads;
    bool quality = false;
    CommandLine cl(kUsage);
    cl.positionals(pos);
    cl.option("-o,--output", output);
    cl.option("--on-error", onError);
    cl.option("--threads", threads);
    cl.flag("--quality", quality);
    if (!cl.parse(argc, argv, kFirstOption)) return 0;
    if (pos.empty() || pos.size() > 2) throw UsageError("expected CAL.json [IN.csv|-]");
    CorrectOptions opt;
    const std::string onErrorText = onError.value_or("stop");
    if (onErrorText == "stop") opt.onBadLine = OnBadLine::Stop;
    else if (onErrorText == "skip") opt.onBadLine = OnBadLine::Skip;
    else throw UsageError("--on-error must be stop or skip");
    if (auto t = integerOption("threads", threads)) {
      if (*t < 0 || *t > 1024) throw UsageError("--threads must be between 0 and 1024");
      opt.threads = unsigned(*t);
    }

    Calibration cal = readCalibrationFile(pos[0]);
    Corrector corrector(cal.model);
    opt.calibrationUnit = cal.unit;
    std::optional<TrustEstimator> trust;
    if (quality) {
      trust.emplace(corrector);
      opt.quality = &*trust;
    }

    int fd = 0;
    std::string inPath = pos.size() == 2 ? pos[1] : "-";
    if (inPath != "-") {
      struct stat st {};
      if (::stat(inPath.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw InputError(inPath, 0, 0, "is a directory, not a file");
      fd = ::open(inPath.c_str(), O_RDONLY | O_CLOEXEC);
      if (fd < 0) throw InputError(inPath, 0, 0, std::string("cannot open: ") + std::strerror(errno));
      opt.inputName = inPath;
    }
    struct FdCloser {
      int fd;
      ~FdCloser() {
        if (fd > 0) ::close(fd);
      }
    } closer{fd};

    std::signal(SIGPIPE, SIG_IGN);  // a closed output pipe is an EPIPE, handled quietly
    bool closed = false;
    CorrectStats stats;
    if (output) {
      AtomicFile file(*output);
      OutputSink sink = [&](std::string_view d) {
        file.write(d);
        return file.ok();  // a failed write (disk full) stops the run; commit() reports it
      };
      stats = correctStream(fd, corrector, opt, sink, &closed);
      file.commit();
    } else {
      // EPIPE (the reader has gone) ends the run quietly with status 0; any other failure
      // (a full disk, a closed stdout) is an error: the corrected data did not arrive.
      OutputSink sink = [](std::string_view d) { return writeStdout(d); };
      stats = correctStream(fd, corrector, opt, sink, &closed);
      if (const int e = stdoutErrno(); e && e != EPIPE) {
        stdoutErrno() = 0;  // reported here, with the exit status; not again at exit
        throw Error(std::string("write error on standard output: ") + std::strerror(e));
      }
    }
    if (stats.skipped)
      std::fprintf(stderr, "fieldcal-cli correct: %zu bad line(s) skipped, %zu corrected\n",
                   stats.skipped, stats.rows);
    return 0;
  });
}

}  // namespace fieldcal::cli
