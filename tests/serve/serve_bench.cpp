// Latency of fieldcal-cli serve at 100 Hz x 4 tools, ~10 s per case (docs/PERFORMANCE.md
// "Live correction latency (serve)"). Not a test: it prints figures, nothing is asserted.
//   fieldcal_serve_bench [fieldcal-cli] [seconds per case]
// Cases: 4 TRANSFORM devices per tick, and one TDATA with 4 elements per tick. In each,
// a fake tracker sends; viewer A is connected through serve, viewer B directly to the
// tracker (the chain without fieldcal). Reported: serve's own figure (last byte read
// upstream -> last byte written to the viewer's socket, from its exit summary), and the
// viewers' receive time (tracker send() call -> last byte received) via serve and direct.
#include <signal.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <regex>

#include "igtl_fakes.h"

using namespace serve_test;
using namespace std::chrono_literals;

namespace {
struct Stats {
  std::size_t n = 0;
  double median = 0, p99 = 0, max = 0;
};
Stats stats(std::vector<double> v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, std::size_t(0.99 * double(v.size())))];
  s.max = v.back();
  return s;
}

void runCase(const std::string& cli, const std::string& cal, const std::string& dir, bool tdata, double seconds) {
  FakeTracker tracker(0);
  ServeProcess serve(cli, {cal, "--connect", "127.0.0.1:" + std::to_string(tracker.port()), "--listen", "0"},
                     dir + (tdata ? "/serve-tdata.log" : "/serve-transform.log"));
  if (serve.port() < 0 || !tracker.waitClients(1, 10s)) {
    std::fprintf(stderr, "serve did not start:\n%s", serve.log().c_str());
    return;
  }
  FakeViewer viaServe(serve.port());
  serve.waitLog(" connected (", 10s);
  FakeViewer direct(tracker.port());
  tracker.waitClients(2, 10s);
  std::map<std::pair<std::string, std::uint32_t>, Clock::time_point> sentAt;
  const int ticks = int(seconds * 100);
  const double q[4] = {0.9, 0.1, 0.3, -0.2};
  auto next = Clock::now();
  std::size_t perTick = tdata ? 1 : 4;
  for (int t = 0; t < ticks; ++t) {
    next += 10ms;
    std::this_thread::sleep_until(next);
    if (tdata) {
      std::vector<Tool> tools;
      for (int k = 0; k < 4; ++k)
        tools.push_back(Tool{"Tool" + std::to_string(k), {500.0 + 100 * k, 1000.0 + t % 100, 800.0}, {q[0], q[1], q[2], q[3]}});
      const std::string m = tdataMessage("Tracker", std::uint32_t(t), 0, tools);
      sentAt[{"Tracker", std::uint32_t(t)}] = Clock::now();
      tracker.send(m);
    } else {
      for (int k = 0; k < 4; ++k) {
        const double p[3] = {500.0 + 100 * k, 1000.0 + t % 100, 800.0};
        const std::string dev = "Tool" + std::to_string(k);
        const std::string m = transformMessage(dev, std::uint32_t(t), 0, p, q);
        sentAt[{dev, std::uint32_t(t)}] = Clock::now();
        tracker.send(m);
      }
    }
  }
  const std::size_t total = std::size_t(ticks) * perTick;
  viaServe.waitCount(total, 10s);
  direct.waitCount(total, 10s);
  serve.stop();
  tracker.stop();
  viaServe.join();
  auto lat = [&](FakeViewer& v) {
    std::vector<double> us;
    for (const Raw& r : v.messages()) {
      auto it = sentAt.find({r.device(), std::uint32_t(r.timestamp() >> 32)});
      if (it != sentAt.end()) us.push_back(std::chrono::duration<double, std::micro>(r.at - it->second).count());
    }
    return stats(us);
  };
  const Stats a = lat(viaServe), b = lat(direct);
  std::smatch m;
  const std::string log = serve.log();
  std::regex re("over ([0-9]+) deliveries: median ([0-9.]+) us, p99 ([0-9.]+) us, max ([0-9.]+) us");
  std::printf("%s at 100 Hz x 4 tools, %.0f s (%zu messages):\n", tdata ? "1 TDATA with 4 elements" : "4 TRANSFORM devices",
              seconds, total);
  if (std::regex_search(log, m, re))
    std::printf("  inside serve (last byte read -> last byte written): median %s us, p99 %s us, max %s us (%s)\n",
                m[2].str().c_str(), m[3].str().c_str(), m[4].str().c_str(), m[1].str().c_str());
  std::printf("  viewer via serve   (tracker send -> received): median %7.1f us, p99 %7.1f us, max %7.1f us (%zu)\n",
              a.median, a.p99, a.max, a.n);
  std::printf("  viewer direct      (tracker send -> received): median %7.1f us, p99 %7.1f us, max %7.1f us (%zu)\n",
              b.median, b.p99, b.max, b.n);
  std::printf("  added by serve: median %.1f us, p99 %.1f us\n", a.median - b.median, a.p99 - b.p99);
}
}  // namespace

int main(int argc, char** argv) {
  ::signal(SIGPIPE, SIG_IGN);
  const std::string cli = argc > 1 ? argv[1] : FIELDCAL_CLI;
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10.0;
  const std::string dir = SERVE_WORK_DIR;
  ::mkdir(dir.c_str(), 0755);
  if (run({cli, "simulate", "--profile", "ac", "--seed", "1", "-o", dir + "/sim"}) != 0 ||
      run({cli, "fit", dir + "/sim/snapshot.csv", "-o", dir + "/cal.json"}) != 0) {
    std::fprintf(stderr, "cannot make the calibration with %s\n", cli.c_str());
    return 1;
  }
  runCase(cli, dir + "/cal.json", dir, false, seconds);
  runCase(cli, dir + "/cal.json", dir, true, seconds);
  return 0;
}
