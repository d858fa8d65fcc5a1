#include "fieldcal/select/free_parameter.h"

#include <cmath>
#include <limits>

#include "fieldcal/base/errors.h"

namespace fieldcal {

namespace {

template <class Objective>
R2Curve scanRange(std::pair<double, double> range, int n, Objective&& f) {
  R2Curve c;
  n = std::max(n, 2);
  const double a = std::log(range.first), b = std::log(range.second);
  for (int k = 0; k < n; ++k) {
    const double v = std::exp(a + (b - a) * double(k) / double(n - 1));
    c.r2.push_back(v);
    c.objective.push_back(f(v));
  }
  return c;
}

}  // namespace

FreeParameter freeParameterOf(const Kernel& kernel) {
  return kernel.usesR2() ? FreeParameter::R2 : FreeParameter::Smoothing;
}

double parameterValue(const FitOptions& o, FreeParameter p) {
  return p == FreeParameter::R2 ? o.r2 : o.smoothing;
}

FitOptions withParameter(FitOptions o, FreeParameter p, double value) {
  (p == FreeParameter::R2 ? o.r2 : o.smoothing) = value;
  return o;
}

double parameterScale(const FitProblem& problem, const Kernel& kernel, FreeParameter p) {
  const double h = problem.meanNearestNeighbour();
  if (p == FreeParameter::R2) return h * h;
  return std::abs(kernel(h * h, 0.0));
}

std::pair<double, double> parameterRange(const FitProblem& problem, const Kernel& kernel, FreeParameter p) {
  if (p == FreeParameter::R2) return r2SearchRange(problem);
  const double s = parameterScale(problem, kernel, p);
  return {1e-3 * s, 1e2 * s};
}

namespace {
// Whether the full fit succeeds (Rippa's leave-one-out does not check the node residual,
// which the fit refuses at e.g. HMQ's largest R^2 on the AC sample).
bool fits(const FitProblem& problem, const FitOptions& o) {
  try {
    return problem.fit(o).diagnostics.rcond >= kSelectionMinRcond;
  } catch (const FitError&) {
    return false;
  }
}

// Marks the ends of the curve whose fit fails as failed, from each end inwards up to the
// first value that fits: what the slider's range is made of (usableRange), for two or
// three fits instead of one per value.
void markFailingEnds(const FitProblem& problem, const FitOptions& base, FreeParameter p, R2Curve& c) {
  auto check = [&](std::size_t k) {
    if (!std::isfinite(c.objective[k])) return false;
    if (fits(problem, withParameter(base, p, c.r2[k]))) return true;
    c.objective[k] = std::numeric_limits<double>::infinity();
    return false;
  };
  for (std::size_t k = c.r2.size(); k-- > 0;)
    if (check(k)) break;
  for (std::size_t k = 0; k < c.r2.size(); ++k)
    if (check(k)) break;
}
}  // namespace

R2Curve scanLoocv(const FitProblem& problem, const FitOptions& base, FreeParameter p, int n) {
  R2Curve c;
  if (p == FreeParameter::Smoothing) {
    // Every lambda from one eigendecomposition (FitProblem::leaveOneOutOverSmoothing):
    // O(N^2) per value instead of a factorisation and an inverse each.
    c = scanRange(parameterRange(problem, base.kernel, p), n, [](double) { return 0.0; });
    const auto loo = problem.leaveOneOutOverSmoothing(base, c.r2);
    for (std::size_t k = 0; k < loo.size(); ++k)
      c.objective[k] = loo[k] && loo[k]->rcond >= kSelectionMinRcond ? loo[k]->rms
                                                                     : std::numeric_limits<double>::infinity();
  } else {
    c = scanRange(parameterRange(problem, base.kernel, p), n,
                  [&](double v) { return loocvObjective(problem, withParameter(base, p, v)); });
  }
  markFailingEnds(problem, base, p, c);
  return c;
}

R2Curve scanTracks(const FitProblem& problem, const FitOptions& base, FreeParameter p,
                   const TrackSet& tracks, int n) {
  return scanRange(parameterRange(problem, base.kernel, p), n,
                   [&](double v) { return tracksObjective(problem, withParameter(base, p, v), tracks); });
}

std::optional<std::pair<double, double>> usableRange(const R2Curve& curve) {
  std::optional<std::pair<double, double>> out;
  for (std::size_t k = 0; k < curve.r2.size() && k < curve.objective.size(); ++k) {
    if (!std::isfinite(curve.objective[k])) continue;
    if (!out) out = std::make_pair(curve.r2[k], curve.r2[k]);
    else out->second = curve.r2[k];
  }
  return out;
}

}  // namespace fieldcal
