#include "fieldcal/select/r2_select.h"

#include <cmath>
#include <limits>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/quality/evaluate.h"

namespace fieldcal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kScanPoints = 25, kGoldenIterations = 30;

template <class Objective>
R2Curve scan(double lo, double hi, int n, Objective&& f) {
  R2Curve c;
  n = std::max(n, 2);
  for (int k = 0; k < n; ++k) {
    double t = double(k) / double(n - 1);
    double r2 = std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo)));
    c.r2.push_back(r2);
    c.objective.push_back(f(r2));
  }
  return c;
}

// Coarse log-spaced scan (robust against several local minima), then golden-section
// search on log R^2 inside the bracket around the best scan point.
template <class Objective>
std::pair<double, double> minimise(double lo, double hi, Objective&& f, R2Curve& curve) {
  curve = scan(lo, hi, kScanPoints, f);
  std::size_t best = 0;
  for (std::size_t k = 1; k < curve.r2.size(); ++k)
    if (curve.objective[k] < curve.objective[best]) best = k;
  if (!std::isfinite(curve.objective[best]))
    throw FitError("no R^2 in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                   "] gives a usable fit");
  double a = std::log(curve.r2[best == 0 ? 0 : best - 1]);
  double b = std::log(curve.r2[std::min(best + 1, curve.r2.size() - 1)]);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = f(std::exp(x1)), f2 = f(std::exp(x2));
  for (int it = 0; it < kGoldenIterations && b - a > 1e-4; ++it) {
    if (f1 < f2) {
      b = x2; x2 = x1; f2 = f1;
      x1 = b - g * (b - a); f1 = f(std::exp(x1));
    } else {
      a = x1; x1 = x2; f1 = f2;
      x2 = a + g * (b - a); f2 = f(std::exp(x2));
    }
  }
  double xr = f1 < f2 ? x1 : x2, fr = std::min(f1, f2);
  if (!(fr <= curve.objective[best])) return {curve.r2[best], curve.objective[best]};
  return {std::exp(xr), fr};
}
}  // namespace

double frankeR2(const FitProblem& p) {
  double R = 1.25 * p.boundingDiameter() / std::sqrt(double(p.size()));
  return R * R;
}

std::pair<double, double> r2SearchRange(const FitProblem& p) {
  double h = p.meanNearestNeighbour();
  return {0.0025 * h * h, 100.0 * h * h};
}

double loocvObjective(const FitProblem& problem, const FitOptions& options) {
  try {
    LeaveOneOut loo = problem.leaveOneOut(options);
    // Keep a margin above the fit's own refusal threshold, so the chosen R^2 refits
    // reliably on any machine.
    return loo.rcond >= kSelectionMinRcond ? loo.rms : kInf;
  } catch (const FitError&) {
    return kInf;
  }
}

double tracksObjective(const FitProblem& problem, const FitOptions& options, const TrackSet& tracks) {
  try {
    FitResult fit = problem.fit(options);
    if (!(fit.diagnostics.rcond >= kSelectionMinRcond)) return kInf;
    Corrector c(fit.model);
    double v = evaluateTracks(&c, tracks).after.max;
    return std::isfinite(v) ? v : kInf;
  } catch (const FitError&) {
    return kInf;
  }
}

R2Curve scanLoocv(const FitProblem& problem, const FitOptions& base, int n) {
  auto [lo, hi] = r2SearchRange(problem);
  return scan(lo, hi, n, [&](double r2) {
    FitOptions o = base;
    o.r2 = r2;
    return loocvObjective(problem, o);
  });
}

R2Curve scanTracks(const FitProblem& problem, const FitOptions& base, const TrackSet& tracks, int n) {
  auto [lo, hi] = r2SearchRange(problem);
  return scan(lo, hi, n, [&](double r2) {
    FitOptions o = base;
    o.r2 = r2;
    return tracksObjective(problem, o, tracks);
  });
}

std::size_t r2SelectionUnits(const FitOptions& base, R2Method method) {
  if (method != R2Method::Loocv && method != R2Method::Tracks) return 0;
  return base.kernel.usesR2() ? std::size_t(kScanPoints + 2 + kGoldenIterations) : 1;
}

R2Selection selectR2(const FitProblem& problem, const FitOptions& base, R2Method method,
                     const TrackSet* tracks, Work* work) {
  R2Selection sel;
  sel.method = method;
  sel.r2 = base.r2;
  sel.objective = std::numeric_limits<double>::quiet_NaN();
  if (method == R2Method::Tracks && (!tracks || tracks->tracks.empty()))
    throw FitError("R^2 method 'tracks' needs a tracks file", FitRemedy::TracksFile);
  if (method == R2Method::Fixed) return sel;
  if (method == R2Method::Franke) {
    sel.r2 = frankeR2(problem);
    return sel;
  }
  const bool byTracks = method == R2Method::Tracks;
  sel.objectiveName = byTracks ? "track_max_deviation" : "loocv_rms";
  const std::string label = std::string("R^2 by ") + (byTracks ? "tracks" : "leave-one-out");
  int evaluations = 0;
  auto objective = [&](double r2) {
    if (work) work->check();
    FitOptions o = base;
    o.r2 = r2;
    const double v = byTracks ? tracksObjective(problem, o, *tracks) : loocvObjective(problem, o);
    if (work) work->step(label + " " + std::to_string(++evaluations));
    return v;
  };
  if (!base.kernel.usesR2()) {  // polyharmonic: nothing to choose
    sel.objective = objective(base.r2);
    return sel;
  }
  auto [lo, hi] = r2SearchRange(problem);
  auto [r2, value] = minimise(lo, hi, objective, sel.curve);
  if (work) work->step(label, r2SelectionUnits(base, method) - std::size_t(evaluations));
  sel.r2 = r2;
  sel.objective = value;
  return sel;
}

}  // namespace fieldcal
