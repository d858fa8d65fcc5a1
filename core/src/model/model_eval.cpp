// Model::evaluate and evaluateRotation: the straightforward scalar evaluation of a fitted
// model, the reference that the fast Corrector (runtime/) is tested against.
#include "fieldcal/model/model.h"

#include "fieldcal/base/rotation.h"
#include "fieldcal/model/local_fit.h"

#include <limits>

namespace fieldcal {

Eigen::Vector3d Model::evaluate(const Eigen::Vector3d& p) const {
  if (local) {
    // Partition of unity: the boxes' interpolants blended by their weights (local_fit.h).
    std::size_t boxes[8];
    double weights[8];
    const int k = localWeights(*local, p, boxes, weights);
    if (k == 0) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
    Eigen::Vector3d blended = Eigen::Vector3d::Zero();
    for (int i = 0; i < k; ++i) blended += weights[i] * evaluateLocalBox(*this, boxes[i], p);
    return blended;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < centers.size(); ++i)
    sum += coefficients[i] * kernel((p - centers[i]).squaredNorm(), r2);
  sum += polyCoefficients.row(0).transpose();
  sum += polyCoefficients.bottomRows<3>().transpose() * p;
  if (target == Target::Displacement) sum += p;
  return sum;
}

Eigen::Quaterniond Model::evaluateRotation(const Eigen::Vector3d& p) const {
  if (!orientation) return Eigen::Quaterniond::Identity();
  if (local) {
    // The boxes' rotation vectors are in one chart (about orientation->reference): blend them there.
    std::size_t boxes[8];
    double weights[8];
    const int k = localWeights(*local, p, boxes, weights);
    if (k == 0) return Eigen::Quaterniond(Eigen::Vector4d::Constant(std::numeric_limits<double>::quiet_NaN()));
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int i = 0; i < k; ++i) g += weights[i] * evaluateLocalBoxRotation(*this, boxes[i], p);
    return orientation->reference * rotationExp(g);
  }
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < centers.size(); ++i)
    g += orientation->coefficients[i] * kernel((p - centers[i]).squaredNorm(), r2);
  g += orientation->polyCoefficients.row(0).transpose();
  g += orientation->polyCoefficients.bottomRows<3>().transpose() * p;
  return orientation->reference * rotationExp(g);
}

}  // namespace fieldcal
