// Brute-force leave-one-out: N refits, each without one node — the independent ground
// truth for Rippa's closed form.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "fieldcal/model/fit.h"

namespace fieldcal::testing {

// Predicted minus held-out target at node k, from the fit without node k.
inline Eigen::Vector3d bruteForceLooError(const std::vector<Eigen::Vector3d>& P,
                                          const std::vector<Eigen::Vector3d>& Q, std::size_t k,
                                          const FitOptions& o) {
  std::vector<Eigen::Vector3d> P2, Q2;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (i != k) {
      P2.push_back(P[i]);
      Q2.push_back(Q[i]);
    }
  return FitProblem(P2, Q2).fit(o).model.evaluate(P[k]) - Q[k];
}

// Predicted minus held-out target at each node of `group`, from one fit without them all.
inline std::vector<Eigen::Vector3d> bruteForceGroupErrors(const std::vector<Eigen::Vector3d>& P,
                                                          const std::vector<Eigen::Vector3d>& Q,
                                                          const std::vector<std::size_t>& group,
                                                          const FitOptions& o) {
  std::vector<bool> out(P.size(), false);
  for (std::size_t k : group) out[k] = true;
  std::vector<Eigen::Vector3d> P2, Q2;
  for (std::size_t i = 0; i < P.size(); ++i)
    if (!out[i]) {
      P2.push_back(P[i]);
      Q2.push_back(Q[i]);
    }
  const Model model = FitProblem(P2, Q2).fit(o).model;
  std::vector<Eigen::Vector3d> e;
  for (std::size_t k : group) e.push_back(model.evaluate(P[k]) - Q[k]);
  return e;
}

}  // namespace fieldcal::testing
