// The one parameter of a model that the desktop app's slider drives, and the objective
// curves over it: R^2 for the multiquadrics (their shape), the smoothing lambda for the
// polyharmonic splines r and r^3 (which are scale-free, so lambda is what is left to
// tune). Both are expressed against a length scale of the snapshot, so that a range and a
// reading "R/h" or "lambda/phi(h)" mean the same at any unit and node spacing.
#pragma once

#include <optional>
#include <utility>

#include "fieldcal/io/tracks.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/select/r2_select.h"

namespace fieldcal {

enum class FreeParameter { R2, Smoothing };

// R^2 when the kernel has a shape parameter, else lambda.
FreeParameter freeParameterOf(const Kernel& kernel);

// The parameter's value in `o`, and `o` with it set.
double parameterValue(const FitOptions& o, FreeParameter p);
FitOptions withParameter(FitOptions o, FreeParameter p, double value);

// The snapshot's scale of the parameter: h^2 for R^2 (so value/scale = (R/h)^2), |phi(h)|
// for lambda (the model choice's own smoothing grid is in these units), h the mean
// nearest-neighbour node spacing.
double parameterScale(const FitProblem& problem, const Kernel& kernel, FreeParameter p);

// The log-spaced range offered for the parameter: r2SearchRange for R^2, and
// [1e-3, 1e2] * |phi(h)| for lambda (below it the fit is the interpolant's to within the
// solver's rounding; the model choice's grid ends at 30 |phi(h)|). lambda = 0, the
// interpolant itself, lies below the range and is offered separately.
std::pair<double, double> parameterRange(const FitProblem& problem, const Kernel& kernel, FreeParameter p);

// Leave-one-out RMS and straight-line maximum deviation on `n` log-spaced values of the
// parameter over parameterRange, the rest of the model as in `base`; +inf where the fit
// fails or is refused (rcond below kSelectionMinRcond). For the leave-one-out curve, whose
// closed form does not run the fit's own checks, the values at its ends are also fitted,
// inwards up to the first that fits, so that usableRange() is where fits succeed.
R2Curve scanLoocv(const FitProblem& problem, const FitOptions& base, FreeParameter p, int n);
R2Curve scanTracks(const FitProblem& problem, const FitOptions& base, FreeParameter p,
                   const TrackSet& tracks, int n);

// The first and last scanned values where the curve is finite (the range where fits
// succeed); nullopt when none is.
std::optional<std::pair<double, double>> usableRange(const R2Curve& curve);

}  // namespace fieldcal
