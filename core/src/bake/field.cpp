// The correction as the baker samples it (field.h).
#include "fieldcal/bake/field.h"

#include <Eigen/Geometry>

#include "fieldcal/base/convex_hull.h"

namespace fieldcal::bake {

CorrectorField::CorrectorField(const Corrector& corrector) : corrector_(corrector) {
  convexHullPlanes(corrector.model().centers, normals_, offsets_);
}

void CorrectorField::correct(const double* in, double* out, std::size_t n, unsigned threads) const {
  corrector_.correctBatch(in, out, n, threads);
}

Eigen::Matrix3d CorrectorField::rotation(const Eigen::Vector3d& p) const {
  if (!corrector_.hasOrientation()) return Eigen::Matrix3d::Identity();
  const double identity[4] = {1, 0, 0, 0};
  double pos[3], q[4];
  corrector_.correctPose(p.data(), identity, pos, q);
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

bool CorrectorField::hasOrientation() const { return corrector_.hasOrientation(); }

// As TrustEstimator::assess's outsideDistance: the largest signed distance to a face plane,
// 0 inside (and everywhere for collinear centres, which have no hull).
bool CorrectorField::trusted(const Eigen::Vector3d& p) const {
  for (std::size_t f = 0; f < normals_.size(); ++f)
    if (normals_[f].dot(p) - offsets_[f] > 0) return false;
  return true;
}

std::vector<Eigen::Vector3d> FrameField::correct(const std::vector<Eigen::Vector3d>& q, unsigned threads) const {
  std::vector<Eigen::Vector3d> in(q.size()), out(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) in[i] = frame_.toCal(q[i]);
  field_.correct(in.empty() ? nullptr : in[0].data(), out.empty() ? nullptr : out[0].data(), q.size(), threads);
  for (auto& p : out) p = frame_.toOut(p);
  return out;
}

Eigen::Vector3d FrameField::correct(const Eigen::Vector3d& q) const {
  const Eigen::Vector3d p = frame_.toCal(q);
  Eigen::Vector3d out;
  field_.correct(p.data(), out.data(), 1, 1);
  return frame_.toOut(out);
}

Eigen::Matrix3d FrameField::rotation(const Eigen::Vector3d& q) const {
  const Eigen::Matrix3d s = frame_.sign.asDiagonal();
  return s * field_.rotation(frame_.toCal(q)) * s;
}

}  // namespace fieldcal::bake
