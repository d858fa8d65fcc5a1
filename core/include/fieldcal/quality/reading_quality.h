/// \file
/// Where to trust a correction (docs/METHOD.md "Where to trust it"): a reading far
/// outside the snapshot's hull is an extrapolation; where the measured lattice folds over
/// itself the map from tracker to true space is not one-to-one, and the correction's
/// Jacobian is near singular or flips sign there.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "fieldcal/fieldcal_export.h"
#include "fieldcal/runtime/corrector.h"

namespace fieldcal {

/// How far to trust the correction of one reading.
struct ReadingQuality {
  /// Distance beyond the convex hull of the measured nodes (0 inside): the largest signed
  /// distance to the hull's face planes, in file units. Exact when the nearest hull
  /// feature is a face, a lower bound near edges and corners.
  double outsideDistance = 0.0;
  /// det of the correction's Jacobian at the reading (1 for no distortion).
  double jacobianDet = 1.0;
  /// The correction is not locally one-to-one: det <= kFoldMinDet (near singular or
  /// flipped) or det >= kFoldMaxDet (the measured lattice is squeezed to a fold).
  bool fold = false;

  /// Whether the correction at the reading can be trusted: not outside the nodes' hull
  /// (outsideDistance > 0) and not in a fold. The one rule behind serve's flags and the
  /// app's red readings.
  bool trusted() const noexcept { return !(outsideDistance > 0.0 || fold); }
};

/// Jacobian determinants at or below this flag a fold (near singular or flipped).
inline constexpr double kFoldMinDet = 0.2;
/// Jacobian determinants at or above this flag a fold (the lattice squeezed together).
inline constexpr double kFoldMaxDet = 5.0;

/// Assesses readings against one corrector: outside the nodes' hull, or where the
/// correction folds. Keeps a reference to the corrector, which must outlive it.
class FIELDCAL_EXPORT TrustEstimator {
 public:
  /// Builds the convex hull of the model's centres (O(N * faces)).
  explicit TrustEstimator(const Corrector& corrector);
  /// The quality of the reading `in` (tracker space, the calibration's units).
  ReadingQuality assess(const double in[3]) const noexcept;
  /// Number of hull face planes (0 when the centres are collinear).
  std::size_t hullFaceCount() const { return normals_.size(); }

 private:
  const Corrector& corrector_;
  std::vector<Eigen::Vector3d> normals_;  ///< outward unit normals
  std::vector<double> offsets_;           ///< n . x = offset on the face
  double step_ = 1e-3;                    ///< finite-difference step for the Jacobian
};

}  // namespace fieldcal
