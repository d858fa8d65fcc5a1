#include "fieldcal/select/trust_map.h"

#include "fieldcal/base/errors.h"
#include "fieldcal/select/kfold.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fieldcal {

ErrorEstimate::ErrorEstimate(const FitProblem& problem, const FitOptions& options)
    : nodes_(problem.measured()) {
  const LeaveOneOut loo = problem.leaveOneOut(options);
  errors_.reserve(loo.errors.size());
  for (const Eigen::Vector3d& e : loo.errors) errors_.push_back(e.norm());
  rms_ = loo.rms;
  max_ = loo.max;
}

ErrorEstimate::ErrorEstimate(const FitProblem& problem, const ModelSpec& spec) : nodes_(problem.measured()) {
  if (spec.form.value == ModelForm::Interpolant) {
    *this = ErrorEstimate(problem, spec.fitOptions());
    return;
  }
  Folds single(problem.size());
  for (std::size_t i = 0; i < single.size(); ++i) single[i] = {i};
  const HeldOut h = simpleKFold(problem, spec.form.value, single);
  if (!std::isfinite(h.summary.mean)) throw FitError("too few nodes to leave one out of this model");
  errors_ = h.errors;
  rms_ = h.summary.rms;
  max_ = h.summary.max;
}

double ErrorEstimate::at(const Eigen::Vector3d& p) const {
  // The k nearest nodes by a bounded insertion sort: k is small and N at most 20 000, so
  // this beats building a tree for the few thousand samples of a slice.
  constexpr int k = kNeighbours;
  std::array<double, k> bestD2;
  std::array<std::size_t, k> bestI{};
  bestD2.fill(std::numeric_limits<double>::infinity());
  int found = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const double d2 = (nodes_[i] - p).squaredNorm();
    if (found == k && d2 >= bestD2[k - 1]) continue;
    int j = std::min(found, k - 1);
    while (j > 0 && bestD2[std::size_t(j - 1)] > d2) {
      bestD2[std::size_t(j)] = bestD2[std::size_t(j - 1)];
      bestI[std::size_t(j)] = bestI[std::size_t(j - 1)];
      --j;
    }
    bestD2[std::size_t(j)] = d2;
    bestI[std::size_t(j)] = i;
    found = std::min(found + 1, k);
  }
  if (found == 0) return 0.0;
  // A reading on a node (to rounding) gets that node's error.
  const double scale = std::max(1.0, bestD2[std::size_t(found - 1)]);
  if (bestD2[0] <= 1e-24 * scale) return errors_[bestI[0]];
  double wsum = 0.0, vsum = 0.0;
  for (int j = 0; j < found; ++j) {
    const double w = 1.0 / bestD2[std::size_t(j)];
    wsum += w;
    vsum += w * errors_[bestI[std::size_t(j)]];
  }
  return vsum / wsum;
}

std::pair<int, int> sliceAxes(int axis) {
  if (axis == 0) return {1, 2};
  if (axis == 1) return {0, 2};
  return {0, 1};
}

SliceSpec defaultSliceSpec(const FitProblem& problem, int axis, double fraction, int cells) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("slice axis must be x, y or z");
  Eigen::Vector3d lo = problem.measured().front(), hi = lo;
  for (const Eigen::Vector3d& p : problem.measured()) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double pad = problem.meanNearestNeighbour();
  lo.array() -= pad;
  hi.array() += pad;
  const auto [u, v] = sliceAxes(axis);
  SliceSpec s;
  s.axis = axis;
  s.position = lo[axis] + std::clamp(fraction, 0.0, 1.0) * (hi[axis] - lo[axis]);
  s.u0 = lo[u];
  s.u1 = hi[u];
  s.v0 = lo[v];
  s.v1 = hi[v];
  const double longer = std::max(s.u1 - s.u0, s.v1 - s.v0);
  const double step = longer / std::max(1, cells - 1);
  s.nu = std::max(2, int(std::lround((s.u1 - s.u0) / step)) + 1);
  s.nv = std::max(2, int(std::lround((s.v1 - s.v0) / step)) + 1);
  return s;
}

Eigen::Vector3d TrustSlice::point(int iu, int iv) const {
  const auto [u, v] = sliceAxes(spec.axis);
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  p[spec.axis] = spec.position;
  p[u] = spec.u0 + (spec.u1 - spec.u0) * double(iu) / double(spec.nu - 1);
  p[v] = spec.v0 + (spec.v1 - spec.v0) * double(iv) / double(spec.nv - 1);
  return p;
}

TrustSlice computeTrustSlice(const ErrorEstimate& errors, const TrustEstimator& trust,
                             const SliceSpec& spec) {
  if (spec.axis < 0 || spec.axis > 2) throw std::invalid_argument("slice axis must be x, y or z");
  if (spec.nu < 2 || spec.nv < 2) throw std::invalid_argument("a slice needs at least 2 x 2 samples");
  if (double(spec.nu) * double(spec.nv) > 4e6)
    throw std::invalid_argument("a slice may have at most 4 million samples");
  for (double c : {spec.position, spec.u0, spec.u1, spec.v0, spec.v1})
    if (!std::isfinite(c)) throw std::invalid_argument("the slice's extent must be finite");
  TrustSlice s;
  s.spec = spec;
  const std::size_t n = std::size_t(spec.nu) * std::size_t(spec.nv);
  s.estimatedError.resize(n);
  s.outsideDistance.resize(n);
  s.jacobianDet.resize(n);
  s.fold.resize(n);
  for (int iv = 0; iv < spec.nv; ++iv) {
    for (int iu = 0; iu < spec.nu; ++iu) {
      const Eigen::Vector3d p = s.point(iu, iv);
      const std::size_t i = s.index(iu, iv);
      const ReadingQuality q = trust.assess(p.data());
      s.estimatedError[i] = errors.at(p);
      s.outsideDistance[i] = q.outsideDistance;
      s.jacobianDet[i] = q.jacobianDet;
      s.fold[i] = q.fold ? 1 : 0;
    }
  }
  return s;
}

}  // namespace fieldcal
