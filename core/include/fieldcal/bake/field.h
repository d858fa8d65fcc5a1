/// \file
/// What the baker samples: the correction f (reading -> corrected), the rotation G(p)
/// and where it is trusted (inside the nodes' convex hull), seen in the output frame of a
/// table (its units, and for an .mha its LPS or RAS axes).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

#include "fieldcal/runtime/corrector.h"

namespace fieldcal::bake {

/// A correction in the calibration's own frame and units.
class Field {
 public:
  virtual ~Field() = default;
  /// out[i] = f(in[i]) for n points stored as x,y,z triples; `threads` = 0: all cores.
  virtual void correct(const double* in, double* out, std::size_t n, unsigned threads) const = 0;
  /// The orientation correction G(p) as a rotation matrix (identity without a model).
  virtual Eigen::Matrix3d rotation(const Eigen::Vector3d& p) const = 0;
  /// Whether the correction has an orientation model.
  virtual bool hasOrientation() const = 0;
  /// Whether p is in the trusted region (inside the nodes' convex hull).
  virtual bool trusted(const Eigen::Vector3d& p) const = 0;
};

/// A calibration's correction through its Corrector (correctBatch, correctPose with the
/// identity quaternion for G). Trusted is TrustEstimator's outsideDistance == 0, computed
/// from the same hull planes (convexHullPlanes of the centres) without the Jacobian that
/// TrustEstimator::assess also evaluates. Keeps a reference to the corrector, which must
/// outlive it.
class CorrectorField final : public Field {
 public:
  explicit CorrectorField(const Corrector& corrector);
  void correct(const double* in, double* out, std::size_t n, unsigned threads) const override;
  Eigen::Matrix3d rotation(const Eigen::Vector3d& p) const override;
  bool hasOrientation() const override;
  bool trusted(const Eigen::Vector3d& p) const override;

 private:
  const Corrector& corrector_;
  std::vector<Eigen::Vector3d> normals_;  ///< the hull's outward unit normals
  std::vector<double> offsets_;           ///< n . x = offset on each face
};

/// The output frame: q = scale * (sign .* p) for a point p of the calibration's frame.
/// scale converts units; sign is (1, 1, 1), or (-1, -1, 1) for tracker coordinates taken
/// as RAS and written in LPS (a rotation by 180 degrees about z, so rotations stay proper).
struct Frame {
  double scale = 1.0;                                ///< output units per calibration unit
  Eigen::Vector3d sign = Eigen::Vector3d::Ones();    ///< +-1 per axis
  Eigen::Vector3d toOut(const Eigen::Vector3d& p) const { return scale * sign.cwiseProduct(p); }
  Eigen::Vector3d toCal(const Eigen::Vector3d& q) const { return sign.cwiseProduct(q) / scale; }
};

/// A Field seen in an output frame: f_out(q) = toOut(f(toCal(q))), G_out = S G S with
/// S = diag(sign). Keeps a reference to the field.
class FrameField {
 public:
  FrameField(const Field& field, Frame frame) : field_(field), frame_(frame) {}
  /// f_out at every point (batched, on `threads` threads; 0: all cores).
  std::vector<Eigen::Vector3d> correct(const std::vector<Eigen::Vector3d>& q, unsigned threads) const;
  /// f_out at one point.
  Eigen::Vector3d correct(const Eigen::Vector3d& q) const;
  /// G_out(q).
  Eigen::Matrix3d rotation(const Eigen::Vector3d& q) const;
  bool hasOrientation() const { return field_.hasOrientation(); }
  bool trusted(const Eigen::Vector3d& q) const { return field_.trusted(frame_.toCal(q)); }
  const Frame& frame() const { return frame_; }

 private:
  const Field& field_;
  Frame frame_;
};

/// The points per thread below which the baker's loops use fewer threads
/// (ParallelOptions::grain, base/parallel.h).
inline constexpr std::size_t kBakeGrain = 64;

}  // namespace fieldcal::bake
