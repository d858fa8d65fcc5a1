#include "fieldcal/select/free_parameter.h"

#include <cmath>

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

R2Curve scanLoocv(const FitProblem& problem, const FitOptions& base, FreeParameter p, int n) {
  return scanRange(parameterRange(problem, base.kernel, p), n,
                   [&](double v) { return loocvObjective(problem, withParameter(base, p, v)); });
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
