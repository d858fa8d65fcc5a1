#include "fieldcal/quality/evaluate.h"

#include <cmath>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/rotation.h"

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
  Accumulator allBefore, allAfter, allAngBefore, allAngAfter;
  for (const auto& tr : tracks.tracks) {
    LineEvaluation line;
    line.name = tr.name;
    line.axis = tr.axis;
    line.samples = tr.samples.size();
    Accumulator before, after, angBefore, angAfter;
    for (const auto& s : tr.samples) {
      double d0 = lineDeviation(s.meas, s, tr.axis);
      Eigen::Vector3d q = corrector ? corrector->correct(s.meas) : s.meas;
      double d1 = lineDeviation(q, s, tr.axis);
      if (s.measQuat && s.trueQuat) {
        const double deg = 180.0 / 3.14159265358979323846;
        double a0 = angleBetween(*s.measQuat, *s.trueQuat) * deg;
        double a1 = a0;
        if (corrector) {
          double qin[4] = {s.measQuat->w(), s.measQuat->x(), s.measQuat->y(), s.measQuat->z()};
          double pos[3], qout[4];
          corrector->correctPose(s.meas.data(), qin, pos, qout);
          a1 = angleBetween(Eigen::Quaterniond(qout[0], qout[1], qout[2], qout[3]), *s.trueQuat) * deg;
        }
        angBefore.add(a0);
        angAfter.add(a1);
        allAngBefore.add(a0);
        allAngAfter.add(a1);
      }
      before.add(d0);
      after.add(d1);
      allBefore.add(d0);
      allAfter.add(d1);
    }
    line.before = before.stats();
    line.after = after.stats();
    if (angBefore.n) {
      line.angleBefore = angBefore.stats();
      line.angleAfter = angAfter.stats();
    }
    ev.lines.push_back(std::move(line));
  }
  ev.samples = allBefore.n;
  ev.before = allBefore.stats();
  ev.after = allAfter.stats();
  if (allAngBefore.n) {
    ev.angleBefore = allAngBefore.stats();
    ev.angleAfter = allAngAfter.stats();
  }
  return ev;
}

}  // namespace fieldcal
