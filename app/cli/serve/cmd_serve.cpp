// fieldcal-cli serve: a live correction proxy over OpenIGTLink. Connects to a tracker
// server (PlusServer or any OpenIGTLink server), corrects TRANSFORM, POSITION and TDATA
// messages with a calibration and serves them to any number of viewers (3D Slicer's
// OpenIGTLinkIF); everything else passes through byte for byte, both ways.
//
// Threads: one upstream reader (which also corrects and queues), one accept thread, a
// writer and a reader per viewer, a reload poller with --reload; the main thread waits
// for SIGINT/SIGTERM.
#include <pthread.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include <igtlStatusMessage.h>

#include "calibration_holder.h"
#include "cli_common.h"
#include "commands.h"
#include "downstream.h"
#include "latency.h"
#include "message_correction.h"
#include "net.h"
#include "upstream.h"
#include "wire.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli serve CAL.json --connect HOST:PORT --listen PORT [options]\n"
    "\n"
    "A live correction proxy over OpenIGTLink: connects as a client to a tracker server\n"
    "(PlusServer, or any OpenIGTLink server) and serves any number of viewers (3D Slicer's\n"
    "OpenIGTLinkIF) on PORT. TRANSFORM, POSITION and TDATA messages are corrected, position\n"
    "and orientation, device names and timestamps kept; every other message passes through\n"
    "byte for byte, and what viewers send goes upstream byte for byte. A pose message that\n"
    "cannot be corrected (bad CRC, header version other than 1 or 2, wrong size, a value\n"
    "that is not finite or beyond any tracker's range (|coordinate| over 10^6 m, a\n"
    "quaternion longer than 10^6), a correction that is not finite in float32) is\n"
    "dropped and logged, never forwarded uncorrected.\n"
    "\n"
    "Readings outside the trusted region (as `correct --quality`: outside the snapshot's\n"
    "hull, or where the correction folds) are still corrected, and flagged: when a device\n"
    "(a TDATA element: its name) leaves the trusted region serve sends a STATUS message\n"
    "with the device's name, code 13 (not ready), error name 'fieldcal:untrusted' and the\n"
    "reason; when it comes back, a STATUS with code 1 (OK), 'fieldcal:trusted'. With\n"
    "--flag-device SUFFIX the flagged readings' device (element) names also get SUFFIX.\n"
    "\n"
    "Stops cleanly on SIGINT/SIGTERM and prints a summary (messages corrected, passed,\n"
    "dropped; latency median and p99, from a message's last byte read upstream to its last\n"
    "byte written to a viewer's socket).\n"
    "\n"
    "options:\n"
    "  --connect HOST:PORT   the tracker server (retried with backoff 0.25 s .. 5 s)\n"
    "  --listen PORT         port for the viewers (0: any free port; the line\n"
    "                        'listening on port N' on stderr says which)\n"
    "  --units U             unit of positions on the wire: mm (default, OpenIGTLink's\n"
    "                        convention), cm, m, in, ft\n"
    "  --reload              watch CAL.json; a changed file is re-verified and swapped in\n"
    "                        atomically (a bad one keeps the current calibration, logged)\n"
    "  --flag-device SUFFIX  also rename flagged readings' devices NAME -> NAMESUFFIX\n"
    "                        (NAME truncated so the result fits 20 bytes)\n"
    "  --queue N             messages queued per viewer before it is dropped as too slow\n"
    "                        (default 1000)\n";

constexpr std::size_t kMaxBody = std::size_t(256) << 20;

struct Counters {
  std::atomic<unsigned long long> corrected{0}, passed{0}, dropped{0}, statuses{0}, up{0}, upLost{0};
};

// Logs the n-th drop of a kind when n is 1..10, 100, 1000, ... (a bad stream cannot flood the log).
class DropLog {
 public:
  void note(const std::string& type, const std::string& device, const std::string& reason) {
    const unsigned long long n = ++count_[reason];
    bool show = n <= 10;
    for (unsigned long long p = 100; !show && p <= n; p *= 10) show = n == p;
    if (show)
      serve::logLine("dropped %s '%s': %s (%llu so far for this reason)", type.c_str(), device.c_str(),
                     reason.c_str(), n);
  }

 private:
  std::map<std::string, unsigned long long> count_;
};
// What the command line asks for.
struct ServeOptions {
  std::string calibration;
  serve::HostPort upstream;
  int listenPort = 0;
  Unit wireUnit = Unit::Millimetre;
  std::string flagSuffix;
  std::size_t queueLimit = 1000;
  bool reload = false;
};

// Returns false for --help (printed).
bool parseServe(int argc, char** argv, ServeOptions& o) {
  std::vector<std::string> pos;
  OptionText connect, listen, units, flagSuffix, queue;
  CommandLine cl(kUsage);
  cl.positionals(pos);
  cl.option("--connect", connect);
  cl.option("--listen", listen);
  cl.option("--units", units);
  cl.option("--flag-device", flagSuffix);
  cl.option("--queue", queue);
  cl.flag("--reload", o.reload);
  if (!cl.parse(argc, argv, kFirstOption)) return false;
  if (pos.size() != 1) throw UsageError("expected one CAL.json");
  if (!connect) throw UsageError("--connect HOST:PORT is required");
  if (!listen) throw UsageError("--listen PORT is required");
  o.calibration = pos[0];
  o.upstream = serve::parseHostPort("--connect", *connect);
  o.listenPort = serve::parsePort("--listen", *listen);
  o.wireUnit = unitOption("units", units).value_or(Unit::Millimetre);
  if (flagSuffix && (flagSuffix->empty() || flagSuffix->size() >= serve::kDeviceNameSize))
    throw UsageError("--flag-device needs a suffix of 1-19 bytes");
  o.flagSuffix = flagSuffix.value_or("");
  if (auto q = integerOption("queue", queue)) {
    if (*q < 1 || *q > 1000000) throw UsageError("--queue must be between 1 and 1000000");
    o.queueLimit = std::size_t(*q);
  }
  return true;
}

// Per device (upstream thread only): in or out of the trusted region, announced to the
// viewers by a STATUS message on every change, and logged at most one line per device a
// second, with the count of the changes it left out (a tool moving along the hull's edge
// at 100 Hz can change state on every reading).
class TrustAnnouncer {
 public:
  TrustAnnouncer(Unit wireUnit, serve::ClientSet& clients, std::atomic<unsigned long long>& statuses)
      : wireUnit_(wireUnit), clients_(clients), statuses_(statuses) {}

  void note(const serve::ReadingFlag& f, std::uint64_t timestamp) {
    TrustState& state = trustOf_[f.device];
    if (f.untrusted == state.untrusted) return;
    state.untrusted = f.untrusted;
    char text[200];
    if (f.untrusted)
      std::snprintf(text, sizeof text, "outside the trusted region: %.4g %s beyond the snapshot's hull%s", f.outside,
                    unitName(wireUnit_), f.fold ? ", the correction folds here" : "");
    else
      std::snprintf(text, sizeof text, "back in the trusted region");
    log(state, f.device, text);
    auto s = std::make_shared<serve::Message>();
    s->bytes = serve::statusMessage(f.device, timestamp,
                                    f.untrusted ? igtl::StatusMessage::STATUS_NOT_READY : igtl::StatusMessage::STATUS_OK,
                                    f.untrusted ? "fieldcal:untrusted" : "fieldcal:trusted", text);
    s->timed = false;
    ++statuses_;
    clients_.broadcast(s);
  }

 private:
  struct TrustState {
    bool untrusted = false;
    std::chrono::steady_clock::time_point lastLogged{};
    unsigned long unlogged = 0;
  };

  static void log(TrustState& state, const std::string& device, const char* text) {
    const auto now = std::chrono::steady_clock::now();
    if (now - state.lastLogged < std::chrono::seconds(1)) {
      ++state.unlogged;
      return;
    }
    if (state.unlogged > 0)
      serve::logLine("device '%s': %s (%lu more changes of trust in the last second not logged)", device.c_str(), text,
                     state.unlogged);
    else
      serve::logLine("device '%s': %s", device.c_str(), text);
    state.lastLogged = now;
    state.unlogged = 0;
  }

  const Unit wireUnit_;
  serve::ClientSet& clients_;
  std::atomic<unsigned long long>& statuses_;
  std::map<std::string, TrustState> trustOf_;
};

void printSummary(const Counters& n, const serve::LatencySummary& l, const serve::ClientSet& clients,
                  const serve::Upstream& upstream, const serve::CalibrationHolder& holder) {
  std::fprintf(stderr,
               "fieldcal-cli serve: summary: %llu messages corrected, %llu passed through, %llu dropped "
               "(uncorrectable poses), %llu trust STATUS sent\n"
               "fieldcal-cli serve: summary: %llu viewer messages forwarded upstream, %llu not (no upstream); "
               "%llu viewers dropped as too slow; %llu upstream connections; %u reloads\n"
               "fieldcal-cli serve: summary: latency (last byte read upstream -> last byte written to a viewer) "
               "over %zu deliveries: median %.1f us, p99 %.1f us, max %.1f us\n",
               n.corrected.load(), n.passed.load(), n.dropped.load(), n.statuses.load(), n.up.load(), n.upLost.load(),
               clients.dropped(), upstream.connections(), holder.reloads(), l.count, l.medianUs, l.p99Us, l.maxUs);
}

// SIGPIPE ignored (writes use MSG_NOSIGNAL anyway); SIGINT/SIGTERM blocked in every thread
// (the threads started later inherit the mask) and taken by sigwait in cmdServe.
sigset_t blockStopSignals() {
  std::signal(SIGPIPE, SIG_IGN);
  sigset_t stopSignals;
  sigemptyset(&stopSignals);
  sigaddset(&stopSignals, SIGINT);
  sigaddset(&stopSignals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stopSignals, nullptr);
  return stopSignals;
}

// Every reload period, until `stop` is set: the calibration file re-verified if changed.
class ReloadWatcher {
 public:
  ReloadWatcher(serve::CalibrationHolder& holder, bool on) {
    if (on) thread_ = std::thread([this, &holder] { run(holder); });
  }
  ~ReloadWatcher() { stop(); }
  ReloadWatcher(const ReloadWatcher&) = delete;
  ReloadWatcher& operator=(const ReloadWatcher&) = delete;
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void run(serve::CalibrationHolder& holder) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!wake_.wait_for(lock, std::chrono::milliseconds(500), [&] { return stopping_; })) {
      lock.unlock();
      holder.poll();
      lock.lock();
    }
  }
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread thread_;
};
}  // namespace

int cmdServe(int argc, char** argv) {
  return guarded("fieldcal-cli serve", kUsage, [&]() -> int {
    ServeOptions opt;
    if (!parseServe(argc, argv, opt)) return 0;
    serve::CalibrationHolder holder(opt.calibration);  // the loader's file:line message, exit 1
    sigset_t stopSignals = blockStopSignals();

    const int listenFd = serve::listenOn(opt.listenPort);  // "port N is in use": exit 1
    struct FdCloser {
      int fd;
      ~FdCloser() { ::close(fd); }
    } closeListen{listenFd};
    {
      auto cal = holder.current();
      serve::logLine("calibration %s: %zu centres, unit %s, %s; readings on the wire in %s", opt.calibration.c_str(),
                     cal->corrector.centerCount(), unitName(cal->unit),
                     cal->corrector.hasOrientation() ? "corrects orientations" : "positions only (orientations kept)",
                     unitName(opt.wireUnit));
    }
    serve::logLine("listening on port %d", serve::boundPort(listenFd));

    Counters n;
    serve::LatencyRecorder latency;
    const serve::MessageCorrector corrector(opt.wireUnit, opt.flagSuffix);
    serve::Upstream* upstreamPtr = nullptr;  // set before any thread starts
    serve::ClientSet clients(listenFd, opt.queueLimit, kMaxBody, latency, [&](const serve::Message& m) {
      if (upstreamPtr->send(m.bytes)) ++n.up;
      else ++n.upLost;
    });
    DropLog dropLog;                                            // upstream thread only
    TrustAnnouncer trust(opt.wireUnit, clients, n.statuses);  // upstream thread only
    serve::Upstream upstream(opt.upstream, kMaxBody, [&](serve::Message&& m) {
      if (!serve::isPoseType(m.header.type)) {
        ++n.passed;
        clients.broadcast(std::make_shared<const serve::Message>(std::move(m)));
        return;
      }
      const std::shared_ptr<const serve::ActiveCalibration> cal = holder.current();  // one for the whole message
      serve::CorrectionResult r = corrector.correct(m.bytes, m.header, *cal);
      if (!r.ok) {
        ++n.dropped;
        dropLog.note(m.header.type, m.header.device, r.reason);
        return;
      }
      ++n.corrected;
      const std::uint64_t timestamp = m.header.timestamp;  // m goes to the viewers now
      clients.broadcast(std::make_shared<const serve::Message>(std::move(m)));
      for (const serve::ReadingFlag& f : r.flags) trust.note(f, timestamp);
    });
    upstreamPtr = &upstream;

    std::thread upstreamThread([&] { upstream.run(); });
    std::thread acceptThread([&] { clients.runAccept(); });
    ReloadWatcher reloader(holder, opt.reload);

    int sig = 0;
    while (sigwait(&stopSignals, &sig) != 0) {
    }
    serve::logLine("stopping (%s)", sig == SIGINT ? "SIGINT" : "SIGTERM");
    upstream.stop();
    upstreamThread.join();
    clients.stop();
    acceptThread.join();
    reloader.stop();
    printSummary(n, latency.summary(), clients, upstream, holder);
    return 0;
  });
}

}  // namespace fieldcal::cli
