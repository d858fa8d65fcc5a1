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
  return problem;
}

}  // namespace fieldcal
