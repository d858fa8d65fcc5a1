#include "fieldcal/io/snapshot_problem.h"

namespace fieldcal {

FitProblem makeFitProblem(const Snapshot& snapshot) {
  FitProblem problem(snapshot.measuredPoints(), snapshot.truePoints());
  if (snapshot.hasOrientation()) {
    std::vector<Eigen::Quaterniond> measured, truth;
    for (const auto& node : snapshot.nodes) {
      measured.push_back(*node.measQuat);
      truth.push_back(*node.trueQuat);
    }
    problem.setOrientations(measured, truth);
  }
  if (snapshot.hasLattice()) {
    std::vector<std::array<int, 3>> ijk;
    for (const auto& node : snapshot.nodes) ijk.push_back(*node.ijk);
    problem.setLatticeIndices(ijk);
  }
  return problem;
}

}  // namespace fieldcal
