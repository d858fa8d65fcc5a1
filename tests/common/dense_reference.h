// An independent reference implementation of the interpolant, written from the equations
// in docs/METHOD.md with plain loops and solved with full-pivoting LU (a different
// algorithm from the core's partial pivoting, in long double), used as ground truth.
#pragma once

#include <Eigen/Dense>

#include <cmath>
#include <vector>

namespace fieldcal::testing {

struct ReferenceFit {
  std::vector<Eigen::Vector3d> centers;
  Eigen::MatrixXd solution;  // (N + m) x 3
  double mu = 0.5, r2 = 0;
  bool polyharmonic = false;
  int m = 0;  // polynomial terms: 0, 1 or 4
  bool displacement = false;

  double phi(double d2) const {
    if (polyharmonic) return mu == 1 ? std::sqrt(d2) : std::pow(d2, 1.5);
    return std::pow(d2 + r2, mu);
  }
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const {
    const long n = long(centers.size());
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    for (long i = 0; i < n; ++i) f += solution.row(i).transpose() * phi((p - centers[size_t(i)]).squaredNorm());
    if (m >= 1) f += solution.row(n).transpose();
    if (m == 4) f += solution.middleRows(n + 1, 3).transpose() * p;
    if (displacement) f += p;
    return f;
  }
};

inline ReferenceFit referenceFit(const std::vector<Eigen::Vector3d>& P,
                                 const std::vector<Eigen::Vector3d>& Q, double mu, double r2,
                                 bool polyharmonic, int m, bool displacement, double lambda = 0) {
  ReferenceFit ref;
  ref.centers = P;
  ref.mu = mu;
  ref.r2 = r2;
  ref.polyharmonic = polyharmonic;
  ref.m = m;
  ref.displacement = displacement;
  const long n = long(P.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + m, n + m);
  Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n + m, 3);
  for (long i = 0; i < n; ++i) {
    for (long j = 0; j < n; ++j) A(i, j) = ref.phi((P[size_t(i)] - P[size_t(j)]).squaredNorm());
    A(i, i) += lambda;
    if (m >= 1) A(i, n) = A(n, i) = 1;
    if (m == 4)
      for (long k = 0; k < 3; ++k) A(i, n + 1 + k) = A(n + 1 + k, i) = P[size_t(i)][k];
    Eigen::Vector3d t = Q[size_t(i)] - (displacement ? P[size_t(i)] : Eigen::Vector3d::Zero());
    y.row(i) = t.transpose();
  }
  // Symmetric Jacobi-style equilibration by the rows' largest entries (r^3 entries reach
  // 1e7 while the tail's are 1), then full-pivoting LU in long double.
  Eigen::VectorXd d(n + m);
  for (long i = 0; i < n + m; ++i) d(i) = 1.0 / std::sqrt(A.row(i).cwiseAbs().maxCoeff());
  using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  MatL As = (d.asDiagonal() * A * d.asDiagonal()).cast<long double>();
  MatL ys = (d.asDiagonal() * y).cast<long double>();
  MatL z = As.fullPivLu().solve(ys);
  ref.solution = d.asDiagonal() * z.cast<double>();
  return ref;
}

}  // namespace fieldcal::testing
