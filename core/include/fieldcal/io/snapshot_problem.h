// The fit problem of a snapshot, as `fieldcal-cli fit` and the GUI build it: its nodes,
// plus their orientations (when every node has both quaternions: the orientation error
// is fitted too).
#pragma once

#include "fieldcal/model/fit.h"
#include "fieldcal/io/snapshot.h"

namespace fieldcal {

FitProblem makeFitProblem(const Snapshot& snapshot);

}  // namespace fieldcal
