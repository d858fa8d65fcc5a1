// The GUI controller path the R^2 slider drives: a new R^2 -> off-thread fit -> corrected
// tracks and their deviations ready to draw (no rendering), at 144 and 1000 nodes.
#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QTemporaryDir>

#include "document.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"
#include "synthetic.h"

using namespace fieldcal;

namespace {
void BM_SliderToTracks(benchmark::State& st) {
  const int n = int(st.range(0));
  QTemporaryDir dir;
  int side = n == 144 ? 6 : 10;
  Snapshot s = fieldcal::testing::latticeSnapshot(side, side, n == 144 ? 4 : 10, 0.3, 5);
  writeSnapshotFile(s, (dir.path() + "/snap.csv").toStdString());
  writeTracksFile(fieldcal::testing::straightTracks(40), (dir.path() + "/tracks.csv").toStdString());
  ui::Document doc;
  QString err;
  if (!doc.openSnapshot(dir.path() + "/snap.csv", &err) || !doc.openTracks(dir.path() + "/tracks.csv", &err)) {
    st.SkipWithError(err.toStdString().c_str());
    return;
  }
  doc.waitForIdle(60000);
  auto [lo, hi] = doc.r2Range();
  int k = 0;
  for (auto _ : st) {
    // Walk the slider back and forth over its range, as a user drags it.
    double t = double(k++ % 50) / 49.0;
    doc.setR2(std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo))));
    doc.waitForIdle(60000);
    auto state = doc.fitState();
    if (!state || (state->ok() && state->correctedTracks.empty())) st.SkipWithError("no tracks");
    benchmark::DoNotOptimize(state);
  }
  st.counters["nodes"] = double(s.nodes.size());
}
}  // namespace

BENCHMARK(BM_SliderToTracks)->Arg(144)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char** argv) {
  QCoreApplication app(argc, argv);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
