// fieldcal-bench, a developer tool (built with the tests, not installed): times the real
// corrector (the code path of `fieldcal-cli correct` and the C API) and the fit on
// synthetic data, beside the plain vectorised direct-sum baseline of baseline_direct_sum.h.
// It was `fieldcal-cli bench`; the options and the output are the same.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "baseline_direct_sum.h"
#include "cli_common.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/io/snapshot.h"

using namespace fieldcal;
using namespace fieldcal::cli;

namespace {
const char* kUsage =
    "usage: fieldcal-bench [--centers N] [--points M] [--threads T] [--json]\n"
    "\n"
    "Times, on a synthetic site with N nodes (default 144) and M readings (default 200000):\n"
    "fitting (one LU solve) and one leave-one-out evaluation; correcting readings one at a\n"
    "time on one thread (the hot path of `correct` and the C API); the batch API on T\n"
    "threads (default 1); and, side by side, a plain vectorised direct sum compiled with\n"
    "-O3 -march=native -ffast-math (the practical limit of the direct method).\n"
    "\n"
    "options:\n"
    "  --centers N   nodes of the synthetic snapshot (default 144)\n"
    "  --points M    readings to correct (default 200000)\n"
    "  --threads T   threads for the batch measurement (default 1; 0 = all cores)\n"
    "  --simd auto|baseline|avx2|avx512\n"
    "                pin the corrector's instruction set (default auto: the best the CPU has)\n"
    "  --snapshot F  time on the nodes of this snapshot instead of a synthetic site\n"
    "                (readings uniform in its measured bounding box; --centers is ignored)\n"
    "  --r2 VALUE    R^2 of the timed fit (default h^2, h the mean node spacing)\n"
    "  --json        print one JSON object\n";

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Runs `f` until at least `minSeconds` have passed (and at least once); returns seconds
// per call, the best of `repeats` rounds (the least disturbed by the rest of the machine).
template <class F>
double timeBest(F&& f, int repeats = 5, double minSeconds = 0.05) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    int calls = 0;
    auto t0 = Clock::now();
    Clock::time_point t1;
    do {
      f();
      ++calls;
      t1 = Clock::now();
    } while (seconds(t0, t1) < minSeconds);
    best = std::min(best, seconds(t0, t1) / calls);
  }
  return best;
}

// Nodes jittered around a lattice filling a 240 cm cube, with a smooth synthetic warp.
void syntheticSite(int n, std::vector<Eigen::Vector3d>& meas, std::vector<Eigen::Vector3d>& truth) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int side = int(std::ceil(std::cbrt(double(n))));
  double h = 240.0 / std::max(1, side - 1);
  for (int k = 0; k < n; ++k) {
    int i = k % side, j = (k / side) % side, l = k / (side * side);
    Eigen::Vector3d t(h * (i + u(rng)), h * (j + u(rng)), h * (l + u(rng)));
    Eigen::Vector3d m(t.x() + 0.08 * (t.y() - 120) + 10 * std::sin(t.z() / 80),
                      t.y() + 0.05 * t.x() + 8 * std::cos(t.x() / 70),
                      t.z() + 0.0004 * (t.x() - 120) * (t.x() - 120));
    truth.push_back(t);
    meas.push_back(m);
  }
}
}  // namespace

int main(int argc, char** argv) {
  return guarded("fieldcal-bench", kUsage, [&]() -> int {
    std::vector<std::string> extra;
    OptionText centers, points, threadsText, simd, snapshot, r2;
    bool json = false;
    CommandLine cl(kUsage);
    cl.positionals(extra);
    cl.option("--centers", centers);
    cl.option("--points", points);
    cl.option("--threads", threadsText);
    cl.flag("--json", json);
    cl.option("--simd", simd);
    cl.option("--snapshot", snapshot);
    cl.option("--r2", r2);
    if (!cl.parse(argc, argv, 1)) return 0;
    if (!extra.empty()) throw UsageError("bench takes no positional arguments");
    long n = integerOption("centers", centers).value_or(144);
    long m = integerOption("points", points).value_or(200000);
    long threads = integerOption("threads", threadsText).value_or(1);
    if (n < 8 || n > 20000) throw UsageError("--centers must be between 8 and 20000");
    if (m < 1 || m > 100000000) throw UsageError("--points must be between 1 and 1e8");
    if (threads < 0 || threads > 1024) throw UsageError("--threads must be between 0 and 1024");
    unsigned usedThreads = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : unsigned(threads);

    std::vector<Eigen::Vector3d> meas, truth;
    if (snapshot) {
      Snapshot snap = readSnapshotFile(*snapshot);
      meas = snap.measuredPoints();
      truth = snap.truePoints();
      n = long(meas.size());
    } else {
      syntheticSite(int(n), meas, truth);
    }
    Eigen::Vector3d lo = meas.front(), hi = meas.front();
    for (const auto& p : meas) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // Small fits are timed as the best of repeated runs; large ones once.
    const int repeats = n <= 1000 ? 5 : 1;
    const double minSeconds = n <= 1000 ? 0.05 : 0.0;
    double prepareMs = 1e3 * timeBest([&] { FitProblem p(meas, truth); }, repeats, minSeconds);
    FitProblem problem(meas, truth);
    FitOptions opt;
    double h = problem.meanNearestNeighbour();
    opt.r2 = numberOption("r2", r2).value_or(h * h);
    if (!(opt.r2 > 0)) throw UsageError("--r2 must be positive");
    FitResult fit = problem.fit(opt);
    double fitMs = 1e3 * timeBest([&] { (void)problem.fit(opt); }, repeats, minSeconds);
    double looMs = n <= 5000 ? 1e3 * timeBest([&] { (void)problem.leaveOneOut(opt); }, repeats, minSeconds) : -1;

    std::string simdName = simd.value_or("auto");
    SimdLevel level = SimdLevel::Auto;
    if (simdName == "baseline") level = SimdLevel::Baseline;
    else if (simdName == "avx2") level = SimdLevel::Avx2;
    else if (simdName == "avx512") level = SimdLevel::Avx512;
    else if (simdName != "auto") throw UsageError("--simd must be auto, baseline, avx2 or avx512");
    if (!Corrector::supports(level)) throw UsageError("this CPU cannot run --simd " + simdName);
    Corrector corrector(fit.model, level);
    std::vector<double> in(3 * std::size_t(m)), out(3 * std::size_t(m));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t j = 0; j < std::size_t(m); ++j)
      for (int k = 0; k < 3; ++k) in[3 * j + std::size_t(k)] = lo[k] + u(rng) * (hi[k] - lo[k]);

    // The hot path: one reading at a time, as a tracker loop calls it.
    double single = timeBest([&] {
      for (long j = 0; j < m; ++j) corrector.correct(&in[3 * std::size_t(j)], &out[3 * std::size_t(j)]);
    });
    double batch = timeBest([&] { corrector.correctBatch(in.data(), out.data(), std::size_t(m), usedThreads); });

    // Baseline on the same centres and coefficients (structure of arrays, HMQ only).
    std::vector<double> cx, cy, cz, ax, ay, az;
    for (long i = 0; i < n; ++i) {
      cx.push_back(fit.model.centers[size_t(i)].x());
      cy.push_back(fit.model.centers[size_t(i)].y());
      cz.push_back(fit.model.centers[size_t(i)].z());
      ax.push_back(fit.model.coefficients[size_t(i)].x());
      ay.push_back(fit.model.coefficients[size_t(i)].y());
      az.push_back(fit.model.coefficients[size_t(i)].z());
    }
    std::vector<double> baseOut(out.size());
    double baseline = timeBest([&] {
      fieldcal_baseline_hmq(cx.data(), cy.data(), cz.data(), ax.data(), ay.data(), az.data(), int(n),
                            opt.r2, in.data(), baseOut.data(), int(m));
    });
    // Sanity: the baseline computes the radial sum only; compare that part.
    double maxDiff = 0;
    for (long j = 0; j < std::min<long>(m, 1000); ++j) {
      Eigen::Vector3d p(in[3 * size_t(j)], in[3 * size_t(j) + 1], in[3 * size_t(j) + 2]);
      Eigen::Vector3d radial = corrector.correct(p) - p - fit.model.polyCoefficients.row(0).transpose() -
                               fit.model.polyCoefficients.bottomRows<3>().transpose() * p;
      Eigen::Vector3d b(baseOut[3 * size_t(j)], baseOut[3 * size_t(j) + 1], baseOut[3 * size_t(j) + 2]);
      maxDiff = std::max(maxDiff, (radial - b).norm() / std::max(1.0, b.norm()));
    }

    double nsSingle = 1e9 * single / double(m), nsBatch = 1e9 * batch / double(m);
    double nsBase = 1e9 * baseline / double(m);
    if (json) {
      nlohmann::json j = {{"centers", n},
                          {"points", m},
                          {"threads", usedThreads},
                          {"simd", simdLevelName(corrector.simdLevel())},
                          {"ns_per_point", nsSingle},
                          {"batch_ns_per_point", nsBatch},
                          {"baseline_ns_per_point", nsBase},
                          {"ratio_to_baseline", nsSingle / nsBase},
                          {"baseline_max_rel_diff", maxDiff},
                          {"r2", opt.r2},
                          {"fit_ms", fitMs},
                          {"prepare_ms", prepareMs},
                          {"loocv_ms", looMs}};
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    }
    std::printf("synthetic site: %ld nodes, %ld readings\n", n, m);
    std::printf("  fit (LU, 3 right-hand sides):   %10.3f ms  (+ %.3f ms distances)\n", fitMs, prepareMs);
    if (looMs >= 0) std::printf("  leave-one-out (Rippa), one R^2: %9.3f ms\n", looMs);
    std::printf("  correct, one reading at a time: %10.2f ns/reading (1 thread, %s)\n", nsSingle,
                simdLevelName(corrector.simdLevel()));
    std::printf("  correct, batch:                 %10.2f ns/reading (%u threads)\n", nsBatch, usedThreads);
    std::printf("  baseline direct sum (-O3 -march=native -ffast-math): %.2f ns/reading\n", nsBase);
    std::printf("  ratio corrector / baseline: %.2f  (max relative difference %.2g)\n", nsSingle / nsBase, maxDiff);
    return 0;
  });
}
