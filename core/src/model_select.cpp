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
  for (double s : {1.0, 2.0, 3.0, 5.0, 10.0}) addSmoothed(3, s);
  addSmoothed(1, 1.0);
  return out;
}

const char* selectionRuleName(SelectionRule rule) {
  return rule == SelectionRule::Minimum ? "minimum" : "one_standard_error";
}

std::optional<SelectionRule> parseSelectionRule(std::string_view text) {
  if (text == "minimum" || text == "min") return SelectionRule::Minimum;
  if (text == "one_standard_error" || text == "1se") return SelectionRule::OneStandardError;
  return std::nullopt;
}

namespace {

const std::vector<std::vector<std::size_t>> kNoGroups;

// Standard error of the mean of the given squared errors.
double meanSquaredErrorSe(const std::vector<double>& sq) {
  if (sq.size() < 2) return 0.0;
  double mean = 0;
  for (double v : sq) mean += v;
  mean /= double(sq.size());
  double var = 0;
  for (double v : sq) var += (v - mean) * (v - mean);
  var /= double(sq.size() - 1);
  return std::sqrt(var / double(sq.size()));
}

}  // namespace

ModelSelection selectModel(const FitProblem& problem, const std::vector<FitOptions>& candidates,
                           SelectionRule rule) {
  ModelSelection sel;
  const auto& interior = problem.interior();
  const std::size_t interiorNodes = std::size_t(std::count(interior.begin(), interior.end(), true));
  // With lattice indices, the score leaves out whole interior lattice planes: that tests
  // the fit in the middle of the cells, which leaving out single nodes cannot (ACCURACY.md).
  std::size_t planeEntries = 0;
  for (const auto& g : problem.latticePlanes())
    for (std::size_t i : g) planeEntries += interior[i] ? 1 : 0;
  const bool byPlanes = planeEntries >= kMinInteriorNodes;
  const bool byInterior = interiorNodes >= kMinInteriorNodes;
  sel.criterion = byPlanes ? "plane_out_interior_rms" : byInterior ? "loocv_interior_rms" : "loocv_rms";
  sel.rule = selectionRuleName(rule);
  sel.bestScore = std::numeric_limits<double>::infinity();
  double bestSe = 0;
  for (const FitOptions& base : candidates) {
    ModelCandidate c;
    c.name = modelName(base);
    c.options = base;
    c.loocvRms = c.loocvInteriorRms = std::numeric_limits<double>::infinity();
    c.effectiveDof = c.planeOutRms = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> sq;  // the squared errors the score is the root mean of
    try {
      // R^2 by leave-one-out for the multiquadrics, then one leave-one-out at the chosen
      // options gives every figure (polyharmonic kernels: that one is all it costs).
      c.options.r2 = base.kernel.usesR2() ? selectR2(problem, base, R2Method::Loocv).r2 : 0.0;
      // One factorisation for both the leave-one-out and the left-out planes.
      const CrossValidation cv =
          problem.crossValidate(c.options, byPlanes ? problem.latticePlanes() : kNoGroups);
      const LeaveOneOut& loo = cv.leaveOneOut;
      if (loo.rcond >= kSelectionMinRcond) {
        c.loocvRms = loo.rms;
        c.loocvInteriorRms = loo.interiorRms;
        c.effectiveDof = loo.effectiveDof;
        if (byPlanes) {
          const GroupsOut& go = cv.groups;
          c.planeOutRms = go.interiorRms;
          for (std::size_t e = 0; e < go.errors.size(); ++e)
            if (interior[go.nodes[e]]) sq.push_back(go.errors[e].squaredNorm());
        } else {
          for (std::size_t k = 0; k < loo.errors.size(); ++k)
            if (!byInterior || interior[k]) sq.push_back(loo.errors[k].squaredNorm());
        }
      } else {
        c.error = "no usable R^2 (the system is too ill-conditioned)";
      }
    } catch (const FitError& e) {
      c.error = e.what();
      c.loocvRms = c.loocvInteriorRms = std::numeric_limits<double>::infinity();
    }
    c.score = !std::isfinite(c.loocvRms) ? std::numeric_limits<double>::infinity()
              : byPlanes                  ? c.planeOutRms
              : byInterior                ? c.loocvInteriorRms
                                          : c.loocvRms;
    if (c.score < sel.bestScore) {
      sel.bestScore = c.score;
      bestSe = meanSquaredErrorSe(sq);
    }
    sel.candidates.push_back(std::move(c));
  }
  if (!(sel.bestScore < std::numeric_limits<double>::infinity()))
    throw FitError("no candidate model could be fitted to this snapshot");
  sel.threshold = rule == SelectionRule::Minimum
                      ? sel.bestScore
                      : std::sqrt(sel.bestScore * sel.bestScore + bestSe);
  // Of the accepted candidates, the fewest degrees of freedom (Minimum accepts only the
  // best score, so this is the smallest score); equal degrees of freedom (all the
  // interpolants have N): the smaller score, then the earlier candidate.
  auto preferred = [](const ModelCandidate& a, const ModelCandidate& b) {
    const double tol = 1e-9 * std::max(a.effectiveDof, b.effectiveDof);
    if (std::abs(a.effectiveDof - b.effectiveDof) > tol) return a.effectiveDof < b.effectiveDof;
    return a.score < b.score;
  };
  bool found = false;
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    if (!(sel.candidates[i].score <= sel.threshold)) continue;
    if (!found || preferred(sel.candidates[i], sel.candidates[sel.chosen])) sel.chosen = i;
    found = true;
  }
  const ModelCandidate& c = sel.candidates[sel.chosen];
  sel.best = c.options;
  sel.score = c.score;
  sel.loocvRms = c.loocvRms;
  return sel;
}

}  // namespace fieldcal

namespace fieldcal {

SelectionInfo selectionRecord(const ModelSelection& selection, bool byTracks) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SelectionInfo info;
  info.method = "auto";
  info.objective = selection.criterion;
  info.objectiveValue = selection.score;
  info.loocvRms = selection.loocvRms;
  info.criterion = selection.criterion;
  info.rule = selection.rule;
  info.threshold = selection.threshold;
  for (const ModelCandidate& c : selection.candidates)
    info.candidates.push_back({c.name, c.options.r2, c.options.smoothing, c.loocvRms,
                               c.loocvInteriorRms, byTracks ? c.trackDeviation : nan,
                               c.effectiveDof, c.planeOutRms});
  return info;
}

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
  // Tunes each candidate's R^2 and computes its leave-one-out figures.
  ModelSelection sel = selectModel(problem, candidates, SelectionRule::Minimum);
  sel.criterion = "track_max_deviation";
  sel.trackDeviation = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    ModelCandidate& c = sel.candidates[i];
    c.trackDeviation = std::isfinite(c.loocvRms) ? tracksObjective(problem, c.options, tracks)
                                                 : std::numeric_limits<double>::infinity();
    c.score = c.trackDeviation;
    if (c.trackDeviation < sel.trackDeviation) {
      sel.trackDeviation = c.trackDeviation;
      sel.chosen = i;
    }
  }
  if (!(sel.trackDeviation < std::numeric_limits<double>::infinity()))
    throw FitError("no candidate model gives a usable correction of the tracks");
  const ModelCandidate& c = sel.candidates[sel.chosen];
  sel.best = c.options;
  sel.score = sel.bestScore = sel.threshold = c.trackDeviation;
  sel.loocvRms = c.loocvRms;
  return sel;
}

}  // namespace fieldcal
