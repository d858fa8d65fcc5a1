#include "fieldcal/select/model_select.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "fieldcal/runtime/corrector.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/quality/evaluate.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/model/lapack_threshold.h"
#include "fieldcal/model/simple_models.h"

namespace fieldcal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

FitOptions interpolant(Kernel k, Target t, PolyTail p) {
  FitOptions o;
  o.kernel = k;
  o.target = t;
  o.poly = p;
  o.r2 = 0.0;
  o.smoothing = 0.0;
  return o;
}

double simpleDof(ModelForm f, const FitProblem& problem) {
  switch (f) {
    case ModelForm::None: return 0.0;
    case ModelForm::Rigid: return 6.0;
    case ModelForm::Affine: return 3.0 * double(1 + problem.tailAxes(problem.planar()).cols());
    case ModelForm::Interpolant: break;
  }
  return double(problem.size());
}

// SE of the mean of the per-node differences a - b (where both are finite).
double pairedStandardError(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d.push_back(a[i] - b[i]);
  return summarizeErrors(d).se;
}

// Scores one family by K-fold; its options are tuned on all nodes.
std::size_t familyUnits(const CandidateFamily& fam) {
  return fam.form == ModelForm::Interpolant ? std::max<std::size_t>(fam.grid.size(), 1) : 1;
}

ModelCandidate scoreFamily(const FitProblem& problem, const CandidateFamily& fam, const Folds& folds, Work* work,
                           int threads) {
  if (work) work->check();
  ModelCandidate c;
  c.name = familyName(fam);
  c.form = fam.form;
  c.tuned = fam.tuned;
  c.options = fam.base;
  c.loocvMean = c.loocvRms = kNaN;
  c.trackDeviation = kNaN;
  if (fam.form != ModelForm::Interpolant) {
    const HeldOut h = simpleKFold(problem, fam.form, folds);
    c.heldOut = h.summary;
    c.heldOutErrors = h.errors;
    c.effectiveDof = simpleDof(fam.form, problem);
    if (!std::isfinite(c.heldOut.mean)) c.error = "too few nodes in a training fold";
    if (work) work->step(c.name);
    return c;
  }
  const std::string label =
      c.name + (fam.tuned == "r2" ? ": R^2" : fam.tuned == "smoothing" ? ": smoothing" : ":");
  const TunedKFold t = tunedKFold(problem, fam.grid, folds, work, label, threads);
  if (work && fam.grid.empty()) work->step(label);
  c.heldOut = t.heldOut.summary;
  c.heldOutErrors = t.heldOut.errors;
  if (!t.error.empty()) {
    c.error = t.error;
    c.heldOut.mean = kInf;
    c.effectiveDof = kNaN;
    return c;
  }
  c.options = fam.grid[t.chosen];
  c.loocvMean = t.loocvMean[t.chosen];
  c.loocvRms = t.loocvRms[t.chosen];
  c.effectiveDof = t.effectiveDof[t.chosen];
  if (!std::isfinite(c.heldOut.mean)) c.error = "a training fold could not be fitted";
  return c;
}

// Simpler first: the forms in order none, rigid, affine, then fewer degrees of freedom.
bool simpler(const ModelCandidate& a, const ModelCandidate& b) {
  auto rank = [](ModelForm f) {
    return f == ModelForm::None ? 0 : f == ModelForm::Rigid ? 1 : f == ModelForm::Affine ? 2 : 3;
  };
  if (rank(a.form) != rank(b.form)) return rank(a.form) < rank(b.form);
  const double tol = 1e-9 * std::max(std::abs(a.effectiveDof), std::abs(b.effectiveDof));
  if (std::abs(a.effectiveDof - b.effectiveDof) > tol) return a.effectiveDof < b.effectiveDof;
  return false;
}

void finishSelection(ModelSelection& sel, SelectionRule rule, double bestSe) {
  sel.rule = selectionRuleName(rule);
  sel.bestScore = kInf;
  for (const auto& c : sel.candidates) sel.bestScore = std::min(sel.bestScore, c.score);
  if (!(sel.bestScore < kInf)) throw FitError("no candidate model could be fitted to this snapshot");
  sel.threshold = rule == SelectionRule::Minimum ? sel.bestScore : sel.bestScore + bestSe;
  // Of the accepted candidates, the simplest; among equally simple ones the smaller score.
  bool found = false;
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const ModelCandidate& c = sel.candidates[i];
    if (!(c.score <= sel.threshold)) continue;
    const ModelCandidate& cur = sel.candidates[sel.chosen];
    const bool better = !found || (rule == SelectionRule::Minimum
                                       ? (c.score < cur.score || (c.score == cur.score && simpler(c, cur)))
                                       : (simpler(c, cur) || (!simpler(cur, c) && c.score < cur.score)));
    if (better) sel.chosen = i;
    found = true;
  }
  sel.score = sel.candidates[sel.chosen].score;
  sel.bestInterpolant = ModelSelection::npos;
  for (std::size_t i = 0; i < sel.candidates.size(); ++i) {
    const ModelCandidate& c = sel.candidates[i];
    if (c.form != ModelForm::Interpolant || !(c.score < kInf)) continue;
    if (sel.bestInterpolant == ModelSelection::npos || c.score < sel.candidates[sel.bestInterpolant].score)
      sel.bestInterpolant = i;
  }
  const bool triedInterpolants =
      std::any_of(sel.candidates.begin(), sel.candidates.end(),
                  [](const ModelCandidate& c) { return c.form == ModelForm::Interpolant; });
  sel.fellBack = triedInterpolants && sel.chosenCandidate().form != ModelForm::Interpolant;
  const auto& chosenErrors = sel.candidates[sel.chosen].heldOutErrors;
  for (auto& c : sel.candidates) c.pairedSe = pairedStandardError(c.heldOutErrors, chosenErrors);
}
}  // namespace

std::string familyName(const CandidateFamily& f) {
  return f.form == ModelForm::Interpolant ? modelName(f.base) : modelFormName(f.form);
}

std::vector<double> r2Grid(const FitProblem& problem) {
  const double h = problem.meanNearestNeighbour();
  std::vector<double> out;
  const int n = 15;
  for (int k = 0; k < n; ++k) {
    const double ratio = std::exp(std::log(0.05) + (std::log(10.0) - std::log(0.05)) * double(k) / (n - 1));
    out.push_back(ratio * ratio * h * h);
  }
  return out;
}

std::vector<double> smoothingGrid(const FitProblem& problem, const Kernel& kernel) {
  const double h = problem.meanNearestNeighbour();
  const double phiH = std::abs(kernel(h * h, 0.0));
  std::vector<double> out;
  for (double s : {0.0, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0}) out.push_back(s * phiH);
  return out;
}

std::vector<CandidateFamily> candidateFamilies(const FitProblem& problem, const ModelSpec& spec) {
  std::vector<CandidateFamily> out;
  const bool shapeFixed = spec.kernel.fixed() || spec.target.fixed() || spec.tail.fixed();
  if (spec.form.fixed() && spec.form.value != ModelForm::Interpolant) {
    out.push_back({spec.form.value, {}, {}, ""});
    return out;
  }
  if (!spec.form.fixed() && !shapeFixed)
    for (ModelForm f : {ModelForm::None, ModelForm::Rigid, ModelForm::Affine}) out.push_back({f, {}, {}, ""});
  std::vector<FitOptions> shapes = {
      interpolant(Kernel::hmq(), Target::Position, PolyTail::None),
      interpolant(Kernel::hmq(), Target::Displacement, PolyTail::Linear),
      interpolant(Kernel::polyharmonic(1), Target::Displacement, PolyTail::Linear),
      interpolant(Kernel::polyharmonic(3), Target::Displacement, PolyTail::Linear),
  };
  // Planar nodes: the linear tail across the plane follows the readings' spread across it
  // (measured data: it predicts held-out nodes better on both measured planar sets), the
  // one in the plane stays constant along the normal; both are tried unless the measured
  // points are coplanar (then only the one in the plane can be fitted).
  std::vector<FitOptions> variants;
  for (const FitOptions& o : shapes) {
    if (o.poly != PolyTail::Linear) {
      variants.push_back(o);
      continue;
    }
    if (!problem.measuredCoplanar()) variants.push_back(o);
    if (problem.planar()) {
      FitOptions p = o;
      p.tailInPlane = true;
      variants.push_back(p);
    }
  }
  std::vector<FitOptions> kept;
  for (const FitOptions& o : variants) {
    if (spec.kernel.fixed() && o.kernel != spec.kernel.value) continue;
    if (spec.target.fixed() && o.target != spec.target.value) continue;
    if (spec.tail.fixed() && (o.poly != spec.tail.value || o.tailInPlane != spec.fitOptions().tailInPlane)) continue;
    kept.push_back(o);
  }
  if (kept.empty()) {
    FitOptions o = interpolant(spec.kernel.fixed() ? spec.kernel.value : Kernel::hmq(),
                               spec.target.fixed() ? spec.target.value : Target::Displacement,
                               spec.tail.fixed() ? spec.tail.value : PolyTail::Linear);
    if (!spec.tail.fixed() && int(o.poly) < o.kernel.minimumPolyDegree()) o.poly = PolyTail::Linear;
    o.tailInPlane = spec.tail.fixed() ? spec.fitOptions().tailInPlane
                                      : o.poly == PolyTail::Linear && problem.measuredCoplanar();
    kept.push_back(o);
  }
  for (FitOptions o : kept) {
    CandidateFamily fam;
    fam.form = ModelForm::Interpolant;
    if (spec.smoothing.fixed()) o.smoothing = spec.smoothing.value;
    if (o.kernel.usesR2() && spec.r2.fixed()) o.r2 = spec.r2.value;
    fam.base = o;
    if (o.kernel.usesR2() && !spec.r2.fixed()) {
      fam.tuned = "r2";
      for (double r2 : r2Grid(problem)) {
        FitOptions g = o;
        g.r2 = r2;
        fam.grid.push_back(g);
      }
    } else if (!o.kernel.usesR2() && !spec.smoothing.fixed()) {
      fam.tuned = "smoothing";
      for (double s : smoothingGrid(problem, o.kernel)) {
        FitOptions g = o;
        g.smoothing = s;
        fam.grid.push_back(g);
      }
    } else {
      fam.grid.push_back(o);
    }
    out.push_back(std::move(fam));
  }
  return out;
}

// Threads for the candidates: one per core below the size where the dense solver leaves
// Eigen (single-threaded) for LAPACK (kLapackMinUnknowns), one above it. There the factorisation already runs
// on every core (OpenBLAS's threads), and two of them at once oversubscribe the cores and
// were slower than one after the other. Measured on this 2-core machine while other
// builds loaded it (load average 5 to 8), so the fastest of several interleaved runs:
// the choice's own time (`fieldcal-cli fit --json` "seconds") of `simulate --profile ac
// --seed 1 --lattice L`, FIELDCAL_THREADS=1 against 2, in two rounds of 5 and 7 runs:
//   N = 144 (6x6x4)      1 thread 0.32 / 0.22 s, 2 threads 0.24 / 0.20 s
//   N = 512 (8x8x8)      1 thread 1.61 / 1.09 s, 2 threads 1.74 / 1.14 s
//   N = 1000 (10x10x10)  1 thread 3.65 / 5.20 s, 2 threads 3.87 / 5.93 s
// (2 threads with OPENBLAS_NUM_THREADS=1 were 0.24 / 0.16, 1.43 / 0.96 and 3.98 / 3.53 s:
// single-threaded BLAS per candidate may be the better split above the threshold, but the
// selection does not own the BLAS's thread count.)

int selectionThreads(std::size_t unknowns, int requested) {
  if (requested > 0) return requested;
  if (unknowns >= kLapackMinUnknowns) return 1;
  return int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
}

std::size_t selectionUnits(const std::vector<CandidateFamily>& families) {
  std::size_t units = 0;
  for (const CandidateFamily& f : families) units += familyUnits(f);
  return units;
}

ModelSelection selectModel(const FitProblem& problem, const std::vector<CandidateFamily>& families,
                           SelectionRule rule, const Folds& folds, Work* work, int threads) {
  if (families.empty()) throw FitError("model selection needs at least one candidate");
  ModelSelection sel;
  sel.criterion = "kfold_mean_error";
  sel.folds = int(folds.size());
  // The families are independent: each is scored into its own slot, the costly ones
  // first (longest first balances the threads: 15 + 7 against 15 + 7 grid values on two).
  // With a single tuned family the threads go to its grid values instead.
  std::vector<ModelCandidate> scored(families.size());
  std::vector<std::size_t> order(families.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return familyUnits(families[a]) > familyUnits(families[b]);
  });
  const std::size_t tuned = std::size_t(std::count_if(families.begin(), families.end(),
                                                      [](const CandidateFamily& f) { return familyUnits(f) > 1; }));
  const int familyThreads = tuned > 1 ? threads : 1, gridThreads = tuned > 1 ? 1 : threads;
  parallelFor(order.size(), familyThreads, work, [&](std::size_t k) {
    const std::size_t i = order[k];
    scored[i] = scoreFamily(problem, families[i], folds, work, gridThreads);
  });
  double bestSe = 0, best = kInf;
  for (ModelCandidate& c : scored) {
    c.score = c.heldOut.mean;
    if (c.score < best) best = c.score, bestSe = c.heldOut.se;
    sel.candidates.push_back(std::move(c));
  }
  finishSelection(sel, rule, bestSe);
  return sel;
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
                                   const std::vector<CandidateFamily>& families, const Folds& folds, Work* work,
                                   int threads) {
  if (tracks.tracks.empty()) throw FitError("model selection by tracks needs at least one track");
  ModelSelection sel = selectModel(problem, families, SelectionRule::Minimum, folds, work, threads);
  sel.criterion = "track_max_deviation";
  parallelFor(sel.candidates.size(), threads, work, [&](std::size_t i) {
    ModelCandidate& c = sel.candidates[i];
    c.trackDeviation = kInf;
    if (!c.error.empty()) {
      c.score = kInf;
      if (work) work->step(c.name + ": tracks");
      return;
    }
    try {
      if (c.form == ModelForm::Interpolant) {
        c.trackDeviation = tracksObjective(problem, c.options, tracks);
      } else {
        const Corrector corrector(fitSimpleModel(problem, c.form));
        c.trackDeviation = evaluateTracks(&corrector, tracks).after.max;
      }
    } catch (const FitError& e) {
      c.error = e.what();
    }
    c.score = std::isfinite(c.trackDeviation) ? c.trackDeviation : kInf;
    if (work) work->step(c.name + ": tracks");
  });
  try {
    finishSelection(sel, SelectionRule::Minimum, 0.0);
  } catch (const FitError&) {
    throw FitError("no candidate model gives a usable correction of the tracks");
  }
  return sel;
}

}  // namespace fieldcal
