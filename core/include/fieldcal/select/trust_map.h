// A map of where to trust a correction, for the GUI's trust map and
// `fieldcal-cli trustmap`: the leave-one-out error at each node (what the correction
// would get wrong there had that node not been measured; Rippa's closed form) spread
// through tracker space, together with TrustEstimator's extrapolation distance and fold
// flag, sampled on a plane slice.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "fieldcal/model/fit.h"
#include "fieldcal/model/model_spec.h"
#include "fieldcal/quality/reading_quality.h"

namespace fieldcal {

class ErrorEstimate {
 public:
  // Leave-one-out errors of the fit `options` on `problem`. Throws FitError when the
  // fit fails (the same conditions as FitProblem::fit).
  ErrorEstimate(const FitProblem& problem, const FitOptions& options);
  // The same for the model a specification describes: an interpolant as above (with its
  // in-plane tail), a simple form (none, rigid, affine) by refitting it without each node.
  ErrorEstimate(const FitProblem& problem, const ModelSpec& spec);

  // |e_k| per node (file units), located at the node's measured (tracker) position.
  const std::vector<double>& nodeErrors() const { return errors_; }
  const std::vector<Eigen::Vector3d>& nodes() const { return nodes_; }
  double rms() const { return rms_; }
  double max() const { return max_; }

  // Estimated correction error at a tracker reading: inverse-distance-squared weighting
  // of the nearest kNeighbours nodes' leave-one-out errors. Exact at a node, bounded by
  // the smallest and largest node error (it never invents an error the data do not
  // show); far outside the nodes it only repeats the nearest ones, which is why the
  // slice also reports the distance beyond the hull.
  double at(const Eigen::Vector3d& reading) const;

  static constexpr int kNeighbours = 8;

 private:
  std::vector<Eigen::Vector3d> nodes_;
  std::vector<double> errors_;
  double rms_ = 0.0, max_ = 0.0;
};

// A regular grid on the plane `coordinate[axis] == position` of tracker space. The grid's
// u and v axes are the other two axes in increasing order (x,y for a z slice; x,z for a
// y slice; y,z for an x slice); sample (iu, iv) is at u0 + iu*du, v0 + iv*dv.
struct SliceSpec {
  int axis = 2;
  double position = 0.0;
  double u0 = 0.0, v0 = 0.0, u1 = 1.0, v1 = 1.0;  // extent on the plane (inclusive)
  int nu = 64, nv = 64;                            // samples along u and v (>= 2)
};

// The axes (u, v) of a slice normal to `axis`.
std::pair<int, int> sliceAxes(int axis);

// A slice through the nodes' bounding box padded by one node spacing h, normal to `axis`,
// at `fraction` (0..1) of the box along it, with about `cells` samples along its longer
// side (square cells).
SliceSpec defaultSliceSpec(const FitProblem& problem, int axis, double fraction, int cells = 64);

struct TrustSlice {
  SliceSpec spec;
  // nu*nv values each, index iv*nu + iu.
  std::vector<double> estimatedError;   // ErrorEstimate::at, file units
  std::vector<double> outsideDistance;  // ReadingQuality::outsideDistance (0 inside the hull)
  std::vector<double> jacobianDet;      // ReadingQuality::jacobianDet
  std::vector<std::uint8_t> fold;       // ReadingQuality::fold
  Eigen::Vector3d point(int iu, int iv) const;
  std::size_t index(int iu, int iv) const { return std::size_t(iv) * std::size_t(spec.nu) + std::size_t(iu); }
};

// Samples the slice. Throws std::invalid_argument for an axis outside 0..2, fewer than two
// samples along u or v, more than 4 million samples, or a non-finite extent.
TrustSlice computeTrustSlice(const ErrorEstimate& errors, const TrustEstimator& trust,
                             const SliceSpec& spec);

}  // namespace fieldcal
