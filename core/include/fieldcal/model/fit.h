// Fitting the interpolant (model.h) to a snapshot: one LU factorisation (partial pivoting) of the
// symmetric indefinite collocation matrix, three right-hand sides (paper §3.1).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "fieldcal/model/model.h"

namespace fieldcal {

// Leave-one-out errors, by Rippa's closed form: e_k = c_k / (A^-1)_kk.
struct LeaveOneOut {
  std::vector<Eigen::Vector3d> errors;  // predicted minus held-out target, per node
  double rms = 0.0;                     // sqrt(mean |e_k|^2)
  double max = 0.0;
  double mean = 0.0;
  double rcond = 0.0;  // of the system it came from
  // The same over the interior nodes only (FitProblem::interior): leaving out a node on
  // the hull makes its prediction an extrapolation, which says little about the
  // correction inside the lattice where it is used. 0 when there are none.
  double interiorRms = 0.0;
  std::size_t interiorCount = 0;
  // Effective degrees of freedom, the trace of the influence matrix H (fitted values =
  // H * targets): n for an interpolant, fewer the more the smoothing. With residuals
  // y - f = s lambda c and c = G y (G the kernel block of M^-1), tr H = n - s lambda tr G.
  double effectiveDof = 0.0;
};

// The solved collocation system M c = y and its inverse, from one factorisation: all that
// Rippa's closed forms need (leave-one-out, K-fold with tuning inside
// the training folds: see kfold.h). Rows 0..n-1 are the kernel rows, the rest the tail's.
struct SystemInverse {
  Eigen::MatrixXd coefficients;  // (n + m) x 3: c (kernel rows unscaled)
  Eigen::MatrixXd inverse;       // (n + m)^2; its kernel block is that of M^-1
  double rcond = 0.0;
};

// The nodes of a fit, validated once. It holds no N x N matrix: each fit assembles its
// system from the points (cheaper at large N than reading cached distances).
class FitProblem {
 public:
  // Throws FitError when sizes differ, values are not finite, there are fewer than two
  // nodes, or two measured points coincide.
  FitProblem(std::vector<Eigen::Vector3d> measured, std::vector<Eigen::Vector3d> truth);
  ~FitProblem();
  FitProblem(FitProblem&&) noexcept;
  FitProblem& operator=(FitProblem&&) noexcept;

  std::size_t size() const { return measured_.size(); }
  const std::vector<Eigen::Vector3d>& measured() const { return measured_; }
  const std::vector<Eigen::Vector3d>& truth() const { return truth_; }
  double meanNearestNeighbour() const { return meanNN_; }  // h

  // Adds orientations (one per node): fit() then also interpolates the orientation error.
  // Throws FitError on a size mismatch or non-finite values.
  void setOrientations(const std::vector<Eigen::Quaterniond>& measured,
                       const std::vector<Eigen::Quaterniond>& truth);
  bool hasOrientations() const { return !rotationTargets_.empty(); }
  // The orientations given to setOrientations (empty without), e.g. for the local fit.
  const std::vector<Eigen::Quaterniond>& measuredOrientations() const { return measuredOrientations_; }
  const std::vector<Eigen::Quaterniond>& trueOrientations() const { return trueOrientations_; }
  double boundingDiameter() const { return diameter_; }   // D of the bounding sphere
  // Whether each node's true position lies inside the convex hull of all true positions
  // by at least a quarter of their spacing (false on the hull's faces, edges, corners).
  const std::vector<bool>& interior() const { return interior_; }

  // Whether the nodes lie in one plane: their true points are thinner than a tenth of
  // their spacing across their best-fitting plane (a board, a desk), or the measured
  // points are coplanar. The recommended fit then also tries the linear tail in the plane
  // (FitOptions::tailInPlane), and readings off the plane fall outside the nodes' hull.
  bool planar() const { return planar_; }
  // The measured points are (numerically) coplanar: a linear tail across the plane would
  // be singular, so only the in-plane tail can be fitted.
  bool measuredCoplanar() const { return measuredCoplanar_; }
  // Unit normal of the measured points' best-fitting plane (their least-spread direction).
  const Eigen::Vector3d& planeNormal() const { return planeNormal_; }
  // Number of tail terms: 0, 1, 4, or 3 for a linear tail in the plane.
  int tailTermCount(const FitOptions& options) const;
  // Directions of the tail's linear terms: x, y, z (3 x 3), or the plane's two in-plane
  // axes (3 x 2).
  const Eigen::Matrix3Xd& tailAxes(bool inPlane) const { return inPlane ? planeAxes_ : spaceAxes_; }

  // Throws FitError when the options are invalid or the system is singular.
  FitResult fit(const FitOptions& options) const;
  LeaveOneOut leaveOneOut(const FitOptions& options) const;
  // leaveOneOut at each smoothing lambda of `base` (its other parts kept), empty where it
  // fails. For a kernel whose order the tail covers (r, r^3 with the linear tail), one
  // eigendecomposition serves every lambda in O(N^2) each (saddle_solver.h,
  // SmoothingLadder); otherwise one factorisation per lambda.
  std::vector<std::optional<LeaveOneOut>> leaveOneOutOverSmoothing(const FitOptions& base,
                                                                   const std::vector<double>& lambdas) const;
  // The system of `options` solved and inverted (throws FitError when it is singular).
  SystemInverse invert(const FitOptions& options) const;

 private:
  std::vector<Eigen::Vector3d> measured_, truth_;
  Eigen::Quaterniond rotationReference_ = Eigen::Quaterniond::Identity();
  std::vector<Eigen::Vector3d> rotationTargets_;  // log(reference^-1 G_i)
  std::vector<Eigen::Quaterniond> measuredOrientations_, trueOrientations_;
  double meanNN_ = 0.0;
  double diameter_ = 0.0;
  std::vector<bool> interior_;
  bool planar_ = false;
  bool measuredCoplanar_ = false;
  Eigen::Vector3d planeNormal_ = Eigen::Vector3d::UnitZ();
  Eigen::Matrix3Xd spaceAxes_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix3Xd planeAxes_;
};

// Indices of two measured points closer than `tolerance`, if any.
std::optional<std::pair<std::size_t, std::size_t>> findCoincidentPoints(
    const std::vector<Eigen::Vector3d>& points, double tolerance);

}  // namespace fieldcal
