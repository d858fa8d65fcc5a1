#include "fieldcal/evaluate.h"

#include <cmath>

#include "fieldcal/corrector.h"

namespace fieldcal {

namespace {
struct Accumulator {
  double max = 0, sumSq = 0, sum = 0;
  std::size_t n = 0;
  void add(double d) {
    max = std::max(max, d);
    sumSq += d * d;
    sum += d;
    ++n;
  }
  DeviationStats stats() const {
    DeviationStats s;
    s.max = max;
    s.rms = n ? std::sqrt(sumSq / double(n)) : 0.0;
    s.mean = n ? sum / double(n) : 0.0;
    return s;
  }
};
}  // namespace

double lineDeviation(const Eigen::Vector3d& p, const TrackSample& sample, int axis) {
  int b = (axis + 1) % 3, c = (axis + 2) % 3;
  double db = p[b] - sample.truth[b], dc = p[c] - sample.truth[c];
  return std::sqrt(db * db + dc * dc);
}

TrackEvaluation evaluateTracks(const Corrector* corrector, const TrackSet& tracks) {
  TrackEvaluation ev;
  Accumulator allBefore, allAfter;
  for (const auto& tr : tracks.tracks) {
    LineEvaluation line;
    line.name = tr.name;
    line.axis = tr.axis;
    line.samples = tr.samples.size();
    Accumulator before, after;
    for (const auto& s : tr.samples) {
      double d0 = lineDeviation(s.meas, s, tr.axis);
      Eigen::Vector3d q = corrector ? corrector->correct(s.meas) : s.meas;
      double d1 = lineDeviation(q, s, tr.axis);
      before.add(d0);
      after.add(d1);
      allBefore.add(d0);
      allAfter.add(d1);
    }
    line.before = before.stats();
    line.after = after.stats();
    ev.lines.push_back(std::move(line));
  }
  ev.samples = allBefore.n;
  ev.before = allBefore.stats();
  ev.after = allAfter.stats();
  return ev;
}

}  // namespace fieldcal
