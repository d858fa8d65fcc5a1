// The fit problem of a snapshot, as `fieldcal-cli fit` and the GUI build it: its nodes,
// plus their orientations (when every node has both quaternions: the orientation error
// is fitted too) and their lattice indices (when every node has i,j,k: model selection
// then validates by leaving out whole lattice planes).
#pragma once

#include "fieldcal/model/fit.h"
#include "fieldcal/io/snapshot.h"

namespace fieldcal {

FitProblem makeFitProblem(const Snapshot& snapshot);

}  // namespace fieldcal
