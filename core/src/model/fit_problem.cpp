// The nodes of a fit, validated once (fit.h FitProblem): sizes, finiteness, coincident
// points, spacing, the hull's interior, planarity, orientations.
#include "fieldcal/model/fit.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "fieldcal/base/convex_hull.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/base/rotation.h"

namespace fieldcal {

int polyTermCount(PolyTail p) { return p == PolyTail::None ? 0 : p == PolyTail::Constant ? 1 : 4; }

std::optional<std::pair<std::size_t, std::size_t>> findCoincidentPoints(
    const std::vector<Eigen::Vector3d>& points, double tolerance) {
  // Sweep in x order: only points within `tolerance` in x can coincide.
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return points[a].x() < points[b].x(); });
  for (std::size_t a = 0; a < order.size(); ++a)
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      if (points[order[b]].x() - points[order[a]].x() > tolerance) break;
      if ((points[order[a]] - points[order[b]]).norm() <= tolerance)
        return std::make_pair(std::min(order[a], order[b]), std::max(order[a], order[b]));
    }
  return std::nullopt;
}

namespace {
// Each point's distance to its nearest other point: a sweep in x order that stops once
// the x gap alone exceeds the best distance (near O(N log N) on a lattice, not O(N^2)).
std::vector<double> nearestNeighbourDistances(const std::vector<Eigen::Vector3d>& pts) {
  const std::size_t n = pts.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pts[a].x() < pts[b].x(); });
  std::vector<double> best2(n, std::numeric_limits<double>::infinity());
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double dx = pts[order[b]].x() - pts[order[a]].x();
      if (dx * dx > best2[order[a]]) break;  // the rest of a's candidates are farther in x
      const double d2 = (pts[order[a]] - pts[order[b]]).squaredNorm();
      best2[order[a]] = std::min(best2[order[a]], d2);
      best2[order[b]] = std::min(best2[order[b]], d2);
    }
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = std::sqrt(best2[i]);
  return out;
}
}  // namespace

FitProblem::FitProblem(std::vector<Eigen::Vector3d> measured, std::vector<Eigen::Vector3d> truth)
    : measured_(std::move(measured)), truth_(std::move(truth)) {
  if (measured_.size() != truth_.size())
    throw FitError("measured and true point counts differ (" + std::to_string(measured_.size()) +
                   " vs " + std::to_string(truth_.size()) + ")");
  if (measured_.size() < 2) throw FitError("a fit needs at least two nodes");
  for (std::size_t i = 0; i < measured_.size(); ++i)
    if (!measured_[i].allFinite() || !truth_[i].allFinite())
      throw FitError("node " + std::to_string(i + 1) + " has a non-finite coordinate");
  const long n = long(measured_.size());
  // No N x N matrix here: a snapshot past the dense limit costs O(N) memory until a
  // dense fit assembles its system.
  double maxD2 = 0;
  for (long j = 0; j < n; ++j)
    for (long i = j + 1; i < n; ++i)
      maxD2 = std::max(maxD2, (measured_[size_t(i)] - measured_[size_t(j)]).squaredNorm());
  diameter_ = std::sqrt(maxD2);
  double tol = 1e-9 * std::max(1.0, diameter_);
  const std::vector<double> nearest = nearestNeighbourDistances(measured_);
  double sumNN = 0;
  for (long i = 0; i < n; ++i) {
    if (nearest[size_t(i)] <= tol)
      throw FitError("two nodes have the same measured position (node " + std::to_string(i + 1) +
                     "): the interpolation system would be singular");
    sumNN += nearest[size_t(i)];
  }
  meanNN_ = sumNN / double(n);
  // Interior nodes, for the leave-one-out figure that ignores extrapolation at the hull.
  // Judged in true space: the measured lattice is warped, and a node on a face bent
  // inwards lies deep inside the measured hull although leaving it out still extrapolates.
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  convexHullPlanes(truth_, normals, offsets);
  double trueSpacing = 0;  // mean nearest-neighbour distance of the true points
  for (double d : nearestNeighbourDistances(truth_)) trueSpacing += d / double(truth_.size());
  interior_.assign(measured_.size(), false);
  if (!normals.empty()) {
    for (std::size_t i = 0; i < measured_.size(); ++i) {
      double depth = std::numeric_limits<double>::infinity();
      for (std::size_t f = 0; f < normals.size(); ++f)
        depth = std::min(depth, offsets[f] - normals[f].dot(truth_[i]));
      interior_[i] = depth >= 0.25 * trueSpacing;
    }
  }
  // Planar nodes (a board, a desk): the tail's normal term would be fitted to the noise of
  // the readings across the plane, or be singular when they are exactly coplanar.
  auto spread = [](const std::vector<Eigen::Vector3d>& pts) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& p : pts) mean += p;
    mean /= double(pts.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov / double(pts.size()));
  };
  const auto measuredSpread = spread(measured_);
  const auto trueSpread = spread(truth_);
  const double trueThickness = std::sqrt(std::max(0.0, trueSpread.eigenvalues()(0)));
  const Eigen::Vector3d mev = measuredSpread.eigenvalues();
  measuredCoplanar_ = !(mev(0) > 1e-18 * mev(2));
  planar_ = trueThickness < 0.1 * trueSpacing || measuredCoplanar_;
  planeNormal_ = measuredSpread.eigenvectors().col(0).normalized();
  planeAxes_ = measuredSpread.eigenvectors().rightCols<2>();
}

int FitProblem::tailTermCount(const FitOptions& o) const {
  return o.poly == PolyTail::None ? 0 : o.poly == PolyTail::Constant ? 1 : 1 + int(tailAxes(o.tailInPlane).cols());
}

void FitProblem::setOrientations(const std::vector<Eigen::Quaterniond>& measured,
                                 const std::vector<Eigen::Quaterniond>& truth) {
  if (measured.size() != size() || truth.size() != size())
    throw FitError("orientations must be given for every node");
  std::vector<Eigen::Quaterniond> errors;
  errors.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) {
    if (!measured[i].coeffs().allFinite() || !truth[i].coeffs().allFinite())
      throw FitError("node " + std::to_string(i + 1) + " has a non-finite orientation");
    errors.push_back(truth[i].normalized() * measured[i].normalized().conjugate());  // G_i
  }
  rotationReference_ = meanRotation(errors);
  measuredOrientations_ = measured;
  trueOrientations_ = truth;
  rotationTargets_.clear();
  for (const auto& g : errors) rotationTargets_.push_back(rotationLog(rotationReference_.conjugate() * g));
}

FitProblem::~FitProblem() = default;
FitProblem::FitProblem(FitProblem&&) noexcept = default;
FitProblem& FitProblem::operator=(FitProblem&&) noexcept = default;

}  // namespace fieldcal
