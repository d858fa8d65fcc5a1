// The dense path of the recommended fit, under recommendFit's single entry point: the
// local fit calls it for the parts it chooses on a subset, with the threads already planned.
#pragma once

#include "fieldcal/select/recommended_fit.h"

namespace fieldcal::detail {

// recommendFit on `problem` as it is: no routing to the local fit, no thread planning
// (options.threads is used as given).
RecommendedFit recommendDenseFit(const FitProblem& problem, const ModelSpec& request, const RecommendOptions& options);

}  // namespace fieldcal::detail
