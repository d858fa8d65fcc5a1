// The recommended fit past the dense limit (docs/METHOD.md "Past the dense limit"): the
// model's parts are chosen by the dense recommended fit on a representative subset (the
// nodes of the central box), then every box of a partition-of-unity fit
// (model/local_fit.h) uses them. Front ends call recommendFit, which routes here; the
// tests call recommendLocalFit directly to lay out the boxes their own way.
#pragma once

#include "fieldcal/model/fit.h"
#include "fieldcal/model/local_fit.h"
#include "fieldcal/select/recommended_fit.h"

namespace fieldcal {

// The nodes of a fit problem: its points and, when it has them, its orientations (the one
// rule for what a local fit is given, whoever calls recommendFit).
LocalNodes localNodesOf(const FitProblem& problem);

// Whether a snapshot of `nodes` nodes is fitted locally when nothing forces a method.
inline bool fitsLocally(std::size_t nodes) { return nodes > kDenseFitLimit; }

// The local fit of `nodes` as `request` asks, the parts resolved as recommendFit resolves
// them on the representative subset (method auto: chosen there by K-fold cross-validation;
// a fixed R^2: as given). A simple form (none, rigid, affine) chosen or asked for is fitted
// to all nodes as it is. R^2 by tracks is refused (the tracks cross the whole site, the
// subset does not). The notes and the selection record say what was done.
RecommendedFit recommendLocalFit(const LocalNodes& nodes, const ModelSpec& request,
                                 const RecommendOptions& options = {}, const LocalFitOptions& local = {});

}  // namespace fieldcal
