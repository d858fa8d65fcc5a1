// Fit and correct against the number of nodes N (144, 500, 1000, 4000), with the plain
// -march=native direct sum beside the corrector in the same run. Run:
//   build/tests/bench/fieldcal_bench_core --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>

#include "baseline_direct_sum.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/select/r2_select.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {

// A jittered lattice of about n nodes over the cave, warped by the analytic test field.
struct Site {
  std::vector<Eigen::Vector3d> meas, truth;
  std::vector<double> queries;  // x,y,z triples inside the volume
};

const Site& site(long n) {
  static std::map<long, Site> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Site s;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3), u(0.0, 1.0);
  int side = int(std::ceil(std::cbrt(double(n))));
  double h = 240.0 / (side - 1);
  for (long k = 0; k < n; ++k) {
    long i = k % side, j = (k / side) % side, l = k / (side * side);
    Eigen::Vector3d t(h * (double(i) + jitter(rng)), h * (double(j) + jitter(rng)), h * (double(l) + jitter(rng)));
    s.truth.push_back(t);
    s.meas.push_back(fieldcal::testing::analyticWarp(t));
  }
  for (int q = 0; q < 4096; ++q) {
    Eigen::Vector3d p = fieldcal::testing::analyticWarp({240 * u(rng), 240 * u(rng), 240 * u(rng)});
    s.queries.insert(s.queries.end(), {p.x(), p.y(), p.z()});
  }
  return cache.emplace(n, std::move(s)).first->second;
}

FitOptions options(const FitProblem& p) {
  FitOptions o;
  o.r2 = p.meanNearestNeighbour() * p.meanNearestNeighbour();
  return o;
}

void BM_Fit(benchmark::State& st) {
  const Site& s = site(st.range(0));
  FitProblem p(s.meas, s.truth);
  FitOptions o = options(p);
  for (auto _ : st) benchmark::DoNotOptimize(p.fit(o));
  st.counters["nodes"] = double(p.size());
}

void BM_LeaveOneOut(benchmark::State& st) {
  const Site& s = site(st.range(0));
  FitProblem p(s.meas, s.truth);
  FitOptions o = options(p);
  for (auto _ : st) benchmark::DoNotOptimize(p.leaveOneOut(o));
}

void BM_SelectR2Auto(benchmark::State& st) {
  const Site& s = site(st.range(0));
  FitProblem p(s.meas, s.truth);
  for (auto _ : st) benchmark::DoNotOptimize(selectR2(p, FitOptions{}, R2Method::Auto));
}

// One reading at a time, as a tracker loop calls it; arg 1 pins the SIMD level.
void BM_CorrectOne(benchmark::State& st) {
  const Site& s = site(st.range(0));
  FitProblem p(s.meas, s.truth);
  auto level = static_cast<SimdLevel>(st.range(1));
  if (!Corrector::supports(level)) {
    st.SkipWithError("SIMD level not supported on this CPU");
    return;
  }
  Corrector c(p.fit(options(p)).model, level);
  std::size_t q = 0;
  double out[3];
  for (auto _ : st) {
    c.correct(&s.queries[3 * q], out);
    benchmark::DoNotOptimize(out);
    q = (q + 1) & 4095;
  }
  st.SetLabel(simdLevelName(c.simdLevel()));
  st.SetItemsProcessed(st.iterations());
}

void BM_BaselineDirectSum(benchmark::State& st) {
  const Site& s = site(st.range(0));
  FitProblem p(s.meas, s.truth);
  FitOptions o = options(p);
  Model m = p.fit(o).model;
  std::vector<double> cx, cy, cz, ax, ay, az;
  for (std::size_t i = 0; i < m.centers.size(); ++i) {
    cx.push_back(m.centers[i].x()); cy.push_back(m.centers[i].y()); cz.push_back(m.centers[i].z());
    ax.push_back(m.coefficients[i].x()); ay.push_back(m.coefficients[i].y()); az.push_back(m.coefficients[i].z());
  }
  std::size_t q = 0;
  double out[3];
  for (auto _ : st) {
    fieldcal_baseline_hmq(cx.data(), cy.data(), cz.data(), ax.data(), ay.data(), az.data(),
                          int(cx.size()), o.r2, &s.queries[3 * q], out, 1);
    benchmark::DoNotOptimize(out);
    q = (q + 1) & 4095;
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_CorrectBatch(benchmark::State& st) {
  const Site& s = site(st.range(0));
  FitProblem p(s.meas, s.truth);
  Corrector c(p.fit(options(p)).model);
  std::vector<double> out(s.queries.size());
  unsigned threads = unsigned(st.range(1));
  for (auto _ : st) {
    c.correctBatch(s.queries.data(), out.data(), 4096, threads);
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(st.iterations() * 4096);
}

}  // namespace

BENCHMARK(BM_Fit)->Arg(144)->Arg(500)->Arg(1000)->Arg(4000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LeaveOneOut)->Arg(144)->Arg(500)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SelectR2Auto)->Arg(144)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CorrectOne)
    ->ArgsProduct({{144, 500, 1000, 4000},
                   {int(SimdLevel::Baseline), int(SimdLevel::Avx2), int(SimdLevel::Avx512)}});
BENCHMARK(BM_BaselineDirectSum)->Arg(144)->Arg(500)->Arg(1000)->Arg(4000);
BENCHMARK(BM_CorrectBatch)->ArgsProduct({{144, 1000}, {1, 2}})->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
