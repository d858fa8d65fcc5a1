#include "fieldcal/model_select.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fieldcal/errors.h"
#include "fieldcal/r2_select.h"

namespace fieldcal {

std::string modelName(const FitOptions& o) {
  return o.kernel.name() + "/" + targetName(o.target) + "/" + polyName(o.poly);
}

std::vector<FitOptions> defaultModelCandidates(double smoothing) {
  std::vector<FitOptions> out;
  auto add = [&](Kernel k, Target t, PolyTail p) {
    FitOptions o;
    o.kernel = k;
    o.target = t;
    o.poly = p;
    o.smoothing = smoothing;
    out.push_back(o);
  };
  add(Kernel::hmq(), Target::Displacement, PolyTail::Linear);
  add(Kernel::polyharmonic(3), Target::Displacement, PolyTail::Linear);
  add(Kernel::polyharmonic(1), Target::Displacement, PolyTail::Linear);
  add(Kernel::rmq(), Target::Displacement, PolyTail::Linear);
  add(Kernel::hmq(), Target::Position, PolyTail::None);  // the paper's model
  return out;
}

std::vector<FitOptions> defaultModelCandidates(const FitProblem& problem, double smoothing) {
  std::vector<FitOptions> out = defaultModelCandidates(smoothing);
  if (smoothing > 0) return out;
  const double h = problem.meanNearestNeighbour();
  auto addSmoothed = [&](int k, double s) {
    FitOptions o;
    o.kernel = Kernel::polyharmonic(k);
    o.r2 = 0.0;
    o.target = Target::Displacement;
    o.poly = PolyTail::Linear;
    o.smoothing = s * o.kernel(h * h, 0.0);
    out.push_back(o);
  };
  for (double s : {1.0, 3.0, 10.0}) addSmoothed(3, s);
  addSmoothed(1, 1.0);
  return out;
}

ModelSelection selectModel(const FitProblem& problem, const std::vector<FitOptions>& candidates) {
  ModelSelection sel;
  const std::size_t interiorNodes =
      std::size_t(std::count(problem.interior().begin(), problem.interior().end(), true));
  const bool byInterior = interiorNodes >= kMinInteriorNodes;
  sel.criterion = byInterior ? "loocv_interior_rms" : "loocv_rms";
  sel.loocvRms = std::numeric_limits<double>::infinity();
  sel.score = std::numeric_limits<double>::infinity();
  for (const FitOptions& base : candidates) {
    ModelCandidate c;
    c.name = modelName(base);
    c.options = base;
    c.loocvRms = c.loocvInteriorRms = std::numeric_limits<double>::infinity();
    try {
      // R^2 by leave-one-out for the multiquadrics, then one leave-one-out at the chosen
      // options gives both figures (polyharmonic kernels: that one is all it costs).
      c.options.r2 = base.kernel.usesR2() ? selectR2(problem, base, R2Method::Loocv).r2 : 0.0;
      const LeaveOneOut loo = problem.leaveOneOut(c.options);
      if (loo.rcond >= kSelectionMinRcond) {
        c.loocvRms = loo.rms;
        c.loocvInteriorRms = loo.interiorRms;
      } else {
        c.error = "no usable R^2 (the system is too ill-conditioned)";
      }
    } catch (const FitError& e) {
      c.error = e.what();
    }
    c.score = byInterior ? c.loocvInteriorRms : c.loocvRms;
    if (c.score < sel.score) {
      sel.score = c.score;
      sel.loocvRms = c.loocvRms;
      sel.best = c.options;
    }
    sel.candidates.push_back(std::move(c));
  }
  if (!(sel.score < std::numeric_limits<double>::infinity()))
    throw FitError("no candidate model could be fitted to this snapshot");
  return sel;
}

}  // namespace fieldcal

namespace fieldcal {

std::pair<TrackSet, TrackSet> splitTracks(const TrackSet& tracks) {
  TrackSet choose, report;
  choose.source = report.source = tracks.source;
  choose.unit = report.unit = tracks.unit;
  for (std::size_t t = 0; t < tracks.tracks.size(); ++t)
    (t % 2 == 0 ? choose : report).tracks.push_back(tracks.tracks[t]);
  return {choose, report};
}

ModelSelection selectModelByTracks(const FitProblem& problem, const TrackSet& tracks,
                                   const std::vector<FitOptions>& candidates) {
  if (tracks.tracks.empty()) throw FitError("model selection by tracks needs at least one track");
  ModelSelection sel = selectModel(problem, candidates);  // tunes each candidate's R^2
  sel.criterion = "track_max_deviation";
  sel.trackDeviation = std::numeric_limits<double>::infinity();
  for (auto& c : sel.candidates) {
    c.trackDeviation = std::isfinite(c.loocvRms) ? tracksObjective(problem, c.options, tracks)
                                                 : std::numeric_limits<double>::infinity();
    c.score = c.trackDeviation;
    if (c.trackDeviation < sel.trackDeviation) {
      sel.trackDeviation = c.trackDeviation;
      sel.score = c.trackDeviation;
      sel.best = c.options;
      sel.loocvRms = c.loocvRms;
    }
  }
  if (!(sel.trackDeviation < std::numeric_limits<double>::infinity()))
    throw FitError("no candidate model gives a usable correction of the tracks");
  return sel;
}

}  // namespace fieldcal
