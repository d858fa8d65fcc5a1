#include "fieldcal/model/simple_models.h"

#include <Eigen/Dense>

#include <numeric>
#include <string>

#include "fieldcal/base/errors.h"

namespace fieldcal {

Eigen::Vector3d simpleDisplacement(const Model& m, const Eigen::Vector3d& p) {
  return m.polyCoefficients.row(0).transpose() + m.polyCoefficients.bottomRows<3>().transpose() * p;
}

Model fitSimpleModel(const FitProblem& problem, ModelForm form, const std::vector<std::size_t>& use) {
  if (form == ModelForm::Interpolant) throw FitError("fitSimpleModel: the interpolant is not a simple model");
  std::vector<std::size_t> nodes = use;
  if (nodes.empty()) {
    nodes.resize(problem.size());
    std::iota(nodes.begin(), nodes.end(), std::size_t(0));
  }
  const auto& P = problem.measured();
  const auto& Q = problem.truth();
  Model m;
  m.form = form;
  // The kernel is never evaluated to any effect (all coefficients are zero); r needs no
  // R^2, so the stored model stays valid for every loader.
  m.kernel = Kernel::polyharmonic(1);
  m.r2 = 0.0;
  m.target = Target::Displacement;
  m.poly = form == ModelForm::None ? PolyTail::None : PolyTail::Linear;
  m.smoothing = 0.0;
  m.centers = P;
  m.coefficients.assign(P.size(), Eigen::Vector3d::Zero());
  if (form == ModelForm::None) return m;

  const double k = double(nodes.size());
  if (form == ModelForm::Rigid) {
    if (nodes.size() < 3) throw FitError("a rigid transform needs at least 3 nodes");
    Eigen::Vector3d pm = Eigen::Vector3d::Zero(), qm = Eigen::Vector3d::Zero();
    for (std::size_t i : nodes) pm += P[i], qm += Q[i];
    pm /= k;
    qm /= k;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (std::size_t i : nodes) H += (P[i] - pm) * (Q[i] - qm).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    // A proper rotation: flip the least significant axis if the best orthogonal map is a
    // reflection (Umeyama 1991).
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
    const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
    const Eigen::Vector3d t = qm - R * pm;
    // p + d(p) = R p + t, so d(p) = t + (R - I) p; the tail stores B^T in rows 1..3.
    m.polyCoefficients.row(0) = t.transpose();
    m.polyCoefficients.bottomRows<3>() = (R - Eigen::Matrix3d::Identity()).transpose();
    return m;
  }
  // Affine: d(p) = a + sum_axes (axis . p) b_axis, by least squares (QR with pivoting).
  // In the plane for planar nodes: the simple model stays conservative across it.
  const Eigen::Matrix3Xd& axes = problem.tailAxes(problem.planar());
  const long terms = 1 + axes.cols();
  if (long(nodes.size()) < terms + 1)
    throw FitError("an affine transform needs at least " + std::to_string(terms + 1) + " nodes");
  Eigen::MatrixXd A(long(nodes.size()), terms), Y(long(nodes.size()), 3);
  for (long r = 0; r < long(nodes.size()); ++r) {
    const std::size_t i = nodes[size_t(r)];
    A(r, 0) = 1.0;
    for (long a = 0; a < axes.cols(); ++a) A(r, 1 + a) = axes.col(a).dot(P[i]);
    Y.row(r) = (Q[i] - P[i]).transpose();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < terms)
    throw FitError("the nodes do not determine an affine transform (they are collinear)");
  const Eigen::MatrixXd X = qr.solve(Y);
  m.polyCoefficients.row(0) = X.row(0);
  m.polyCoefficients.bottomRows<3>() = axes * X.bottomRows(terms - 1);
  return m;
}

}  // namespace fieldcal
