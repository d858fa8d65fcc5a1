// The simpler models the recommended fit compares the interpolant with (do no harm): no
// correction, a rigid transform and an affine transform of the readings, each fitted by
// least squares to the nodes. As the interpolant, they map a reading p to p + d(p), here
// with d(p) = a + B p, so a Model with zero kernel coefficients holds them exactly.
#pragma once

#include <cstddef>
#include <vector>

#include "fieldcal/model/fit.h"

namespace fieldcal {

// Fits `form` (None, Rigid or Affine) to the nodes `use` of `problem` (all nodes when
// empty). Rigid: the rotation and translation closest to the nodes (Kabsch/Umeyama
// without scale, proper rotations only). Affine: least squares over [1 x y z], or over
// the two in-plane axes for a planar problem (FitProblem::tailAxes), so that nothing is
// fitted along the normal. The model keeps every node as a centre (zero coefficient), so
// the trust estimate still knows the snapshot's hull. No orientation model: orientations
// pass through. Throws FitError for an interpolant form or too few nodes.
Model fitSimpleModel(const FitProblem& problem, ModelForm form,
                     const std::vector<std::size_t>& use = {});

// d(p) of a simple model (its tail), without the sum over centres: for cross-validation.
Eigen::Vector3d simpleDisplacement(const Model& model, const Eigen::Vector3d& p);

}  // namespace fieldcal
