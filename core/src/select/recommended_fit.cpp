// The recommended fit (recommended_fit.h): validate the request, then one of three paths
// (a simple form as it is, the model chosen by cross-validation, or only R^2 chosen), then
// the plane of a planar snapshot.
#include "fieldcal/select/recommended_fit.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/memory_policy.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/select/local_recommended.h"
#include "fieldcal/model/simple_models.h"
#include "select/dense_recommended.h"
#include "select/fit_threads.h"

namespace fieldcal {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string g3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The default of each part that is neither the user's nor chosen earlier (a request may
// carry the parts an earlier recommended fit chose: they are kept unless method Auto
// chooses again).
void applyDefaults(ModelSpec& s) {
  auto reset = [](auto& part, auto value) {
    if (part.origin == PartOrigin::Default) part = {value, PartOrigin::Default, ""};
  };
  reset(s.form, ModelForm::Interpolant);
  reset(s.kernel, Kernel::hmq());
  reset(s.target, Target::Displacement);
  reset(s.tail, PolyTail::Linear);
  reset(s.smoothing, 0.0);
}

SelectionInfo::Candidate recordOf(const ModelCandidate& c) {
  SelectionInfo::Candidate k;
  k.model = c.name;
  k.form = modelFormName(c.form);
  k.r2 = c.form == ModelForm::Interpolant && c.options.kernel.usesR2() ? c.options.r2 : 0.0;
  k.smoothing = c.form == ModelForm::Interpolant ? c.options.smoothing : 0.0;
  k.heldOutMean = c.heldOut.mean;
  k.heldOutSe = c.heldOut.se;
  k.heldOutP95 = c.heldOut.p95;
  k.heldOutMax = c.heldOut.max;
  k.pairedSe = c.pairedSe;
  k.loocvMean = c.loocvMean;
  k.loocvRms = c.loocvRms;
  k.effectiveDof = c.effectiveDof;
  k.trackDeviation = c.trackDeviation;
  return k;
}

// Resolves the parts of `s` from the chosen candidate of `sel`.
void resolveFromSelection(ModelSpec& s, const ModelSelection& sel,
                          const std::vector<CandidateFamily>& families) {
  const ModelCandidate& c = sel.chosenCandidate();
  const std::string& how = sel.criterion;
  if (!s.form.fixed()) s.form.choose(c.form, sel.fellBack ? "do_no_harm" : how);
  if (c.form != ModelForm::Interpolant) {
    // The stored model of a simple form (simple_models.h): r with zero coefficients and
    // the transform in the displacement's tail. Not chosen: they are what the form is.
    s.kernel = {Kernel::polyharmonic(1), PartOrigin::Default, ""};
    s.target = {Target::Displacement, PartOrigin::Default, ""};
    s.tail = {c.form == ModelForm::None ? PolyTail::None : PolyTail::Linear, PartOrigin::Default, ""};
    s.r2 = {0.0, PartOrigin::Default, ""};
    if (!s.smoothing.fixed()) s.smoothing = {0.0, PartOrigin::Default, ""};
    return;
  }
  // A part is chosen when the interpolant families differed in it; otherwise it is the
  // default that the fixed parts left.
  bool kernels = false, targets = false, tails = false;
  const FitOptions* first = nullptr;
  for (const CandidateFamily& f : families) {
    if (f.form != ModelForm::Interpolant) continue;
    if (!first) {
      first = &f.base;
      continue;
    }
    kernels |= f.base.kernel != first->kernel;
    targets |= f.base.target != first->target;
    tails |= f.base.poly != first->poly || f.base.tailInPlane != first->tailInPlane;
  }
  auto resolve = [&](auto& part, auto value, bool differed) {
    if (part.fixed()) return;
    if (differed) part.choose(value, how);
    else part = {value, PartOrigin::Default, ""};
  };
  resolve(s.kernel, c.options.kernel, kernels);
  resolve(s.target, c.options.target, targets);
  resolve(s.tail, c.options.poly, tails);
  s.tailInPlane = c.options.poly == PolyTail::Linear && c.options.tailInPlane;
  if (!c.options.kernel.usesR2()) s.r2 = {0.0, PartOrigin::Default, ""};
  else if (!s.r2.fixed()) s.r2.choose(c.options.r2, "loocv_mean_error");
  if (!s.smoothing.fixed()) {
    if (c.tuned == "smoothing") s.smoothing.choose(c.options.smoothing, "loocv_mean_error");
    else s.smoothing = {c.options.smoothing, PartOrigin::Default, ""};
  }
}

std::string fallbackNote(const ModelSelection& sel, const std::string& units) {
  const ModelCandidate& c = sel.chosenCandidate();
  const std::string u = units.empty() ? "" : " " + units;
  std::string what = c.form == ModelForm::None    ? "no correction"
                     : c.form == ModelForm::Rigid ? "a rigid transform"
                                                  : "an affine transform";
  std::string line = "do no harm: in " + std::to_string(sel.folds) + "-fold cross-validation no interpolant beat " +
                     what + " (held-out mean error " + g3(c.score) + u;
  if (sel.bestInterpolant != ModelSelection::npos) {
    const ModelCandidate& b = sel.candidates[sel.bestInterpolant];
    line += "; best interpolant " + b.name + ": " + g3(b.score) + u;
  }
  line += "), so the calibration applies " + what + " instead";
  return line;
}
// The request with its fold settings resolved; refuses the user's numbers when they are
// unusable, whatever form would win: a request is refused, not half applied.
ModelSpec validatedRequest(const ModelSpec& request) {
  ModelSpec s = request;
  if (s.folds == 0) s.folds = kDefaultFoldCount;
  if (s.foldSeed == 0) s.foldSeed = kDefaultFoldSeed;
  if (s.folds < 2) throw FitError("cross-validation needs at least 2 folds");
  if (s.smoothing.origin != PartOrigin::Default && !(std::isfinite(s.smoothing.value) && s.smoothing.value >= 0))
    throw FitError("smoothing must be a finite number >= 0 (got " + formatDouble(s.smoothing.value) + ")");
  if (s.r2.fixed() && !(std::isfinite(s.r2.value) && s.r2.value > 0))
    throw FitError("R^2 must be a positive finite number (got " + formatDouble(s.r2.value) + ")");
  return s;
}

// A simple form that is the user's, or that an earlier choice made, fitted as it is.
void fitSimpleAsIs(const FitProblem& problem, ModelSpec& s, RecommendedFit& out) {
  applyDefaults(s);
  out.fit.model = fitSimpleModel(problem, s.form.value);
  s.kernel = {out.fit.model.kernel, PartOrigin::Default, ""};
  s.target = {Target::Displacement, PartOrigin::Default, ""};
  s.tail = {out.fit.model.poly, PartOrigin::Default, ""};
  s.r2 = {0.0, PartOrigin::Default, ""};
}

void recordSelection(const ModelSelection& sel, const std::string& units, RecommendedFit& out) {
  SelectionInfo& rec = out.record;
  const ModelCandidate& c = sel.chosenCandidate();
  rec.objective = sel.criterion;
  rec.objectiveValue = sel.score;
  rec.loocvRms = c.loocvRms;
  rec.criterion = sel.criterion;
  rec.rule = sel.rule;
  rec.threshold = sel.threshold;
  rec.folds = sel.folds;
  rec.foldSeed = sel.foldSeed;
  rec.chosen = long(sel.chosen);
  rec.fellBack = sel.fellBack;
  for (const ModelCandidate& k : sel.candidates) rec.candidates.push_back(recordOf(k));
  if (sel.fellBack) {
    rec.note = fallbackNote(sel, units);
    out.notes.push_back(rec.note);
  }
}

// Method Auto: the whole model chosen by K-fold cross-validation over the candidate
// families, or by the straightness of half the tracks when tracks are given.
// The threads for a problem's choice (progress.h).
int threadsFor(const FitProblem& problem, const SelectControl& control) {
  const std::size_t tail = std::size_t(problem.tailAxes(problem.planar()).cols()) + 1;
  return selectionThreads(problem.size() + tail, control.threads);
}

void chooseModel(const FitProblem& problem, ModelSpec& s, const TrackSet* tracks,
                 const std::string& units, const SelectControl& control, RecommendedFit& out) {
  const std::vector<CandidateFamily> families = candidateFamilies(problem, s);
  const Folds folds = makeFolds(problem.size(), s.folds, s.foldSeed);
  // Units: the candidates, their track evaluations, the final fit.
  Work work(control, selectionUnits(families) + (tracks ? families.size() : 0) + 1);
  const int threads = threadsFor(problem, control);
  ModelSelection sel;
  if (tracks) {
    auto [choose, report] = splitTracks(*tracks);
    sel = selectModelByTracks(problem, choose, families, folds, &work, threads);
    for (const auto& t : choose.tracks) out.choosingTracks.push_back(t.name);
    for (const auto& t : report.tracks) out.heldOutTracks.push_back(t.name);
  } else {
    sel = selectModel(problem, families, s.rule, folds, &work, threads);
  }
  work.check();
  sel.foldSeed = s.foldSeed;
  resolveFromSelection(s, sel, families);
  const ModelCandidate& c = sel.chosenCandidate();
  if (c.form == ModelForm::Interpolant) out.fit = problem.fit(c.options);
  else out.fit.model = fitSimpleModel(problem, c.form);
  work.finish("fitted " + c.name);
  recordSelection(sel, units, out);
  if (tracks) {
    std::string used, held;
    for (const auto& t : out.choosingTracks) used += (used.empty() ? "" : ",") + t;
    for (const auto& t : out.heldOutTracks) held += (held.empty() ? "" : ",") + t;
    out.notes.push_back("model chosen on tracks " + used + "; held out for evaluation: " +
                        (held.empty() ? std::string("(none)") : held));
  }
  out.selection = std::move(sel);
}

// Methods Fixed, Franke, Loocv, Tracks: the model's parts as requested (defaults where
// unset), only R^2 chosen (not at all for Fixed).
void fitWithR2Method(const FitProblem& problem, ModelSpec& s, const TrackSet* tracks,
                     bool computeLoocv, const SelectControl& control, RecommendedFit& out) {
  SelectionInfo& rec = out.record;
  applyDefaults(s);
  if (s.tail.origin == PartOrigin::Default) {
    if (int(s.tail.value) < s.kernel.value.minimumPolyDegree()) s.tail.value = PolyTail::Linear;
    s.tailInPlane = s.tail.value == PolyTail::Linear && problem.measuredCoplanar();
  }
  FitOptions o = s.fitOptions();
  // Units: the R^2 choice, the fit, its leave-one-out figure (progress only for a choice).
  const std::size_t choice = o.kernel.usesR2() ? r2SelectionUnits(o, s.method) : 0;
  SelectControl quiet = control;
  if (choice == 0) quiet.progress = nullptr;  // a fit that chooses nothing: cancel only
  Work work(std::move(quiet), choice + 1 + (computeLoocv ? 1 : 0));
  if (s.method == R2Method::Fixed) {
    if (o.kernel.usesR2() && !s.r2.fixed()) throw FitError("a fixed R^2 needs a value");
  } else if (o.kernel.usesR2()) {
    const R2Selection r = selectR2(problem, o, s.method, tracks, &work);
    o.r2 = r.r2;
    s.r2.choose(r.r2, s.method == R2Method::Franke ? std::string("franke") : r.objectiveName);
    rec.objective = r.objectiveName;
    rec.objectiveValue = r.objectiveName.empty() ? kNaN : r.objective;
  }
  if (!o.kernel.usesR2()) s.r2 = {0.0, PartOrigin::Default, ""};
  work.check();
  out.fit = problem.fit(s.fitOptions());
  work.step("fitted " + modelName(s.fitOptions()));
  if (computeLoocv) {
    work.check();
    const double loo = loocvObjective(problem, s.fitOptions());
    rec.loocvRms = std::isfinite(loo) ? loo : kNaN;
  }
  work.finish("fitted " + modelName(s.fitOptions()));
}

// Whether the tail lies in the nodes' plane, and a note saying what that means.
void resolvePlane(const FitProblem& problem, ModelSpec& s, RecommendedFit& out) {
  const bool linearTail = out.fit.model.poly == PolyTail::Linear;
  if (s.form.value == ModelForm::Affine) s.tailInPlane = problem.planar();
  if (!linearTail) s.tailInPlane = false;
  s.planeNormal = s.tailInPlane ? problem.planeNormal() : Eigen::Vector3d::Zero();
  if (!problem.planar() || !linearTail) return;
  const Eigen::Vector3d& n = problem.planeNormal();
  const std::string normal = "(normal " + g3(n.x()) + ", " + g3(n.y()) + ", " + g3(n.z()) + ")";
  out.notes.push_back(
      s.tailInPlane
          ? "the nodes lie in one plane " + normal +
                ": the linear tail is fitted in the plane (it has no term along the normal), and "
                "readings off the plane are flagged as outside the nodes' hull"
          : "the nodes lie in one plane " + normal +
                ": the linear tail also follows the readings' spread across it (" +
                (s.tail.fixed() ? std::string("as asked") : "it predicted held-out nodes better") +
                "); readings off the plane are extrapolations and are flagged as outside the "
                "nodes' hull");
}
}  // namespace

void checkFitSize(std::size_t nodes) {
  if (nodes <= kMaxCalibrationNodes) return;
  // A dense fit holds at least the (N+4)^2 system twice (the matrix and its factor):
  // 16 N^2 bytes; a choice of the model also holds the kernel block of its inverse.
  const double n = double(nodes);
  const double denseGiB = 16.0 * n * n / double(1u << 30);
  char need[64];
  std::snprintf(need, sizeof need, "%.0f", denseGiB);
  throw FitError(std::to_string(nodes) + " nodes: a calibration file holds at most " +
                 std::to_string(kMaxCalibrationNodes) +
                 " (the loader's cap), so a fit of them could not be loaded back (a dense fit of " +
                 std::to_string(nodes) + " nodes would also need at least " + need +
                 " GiB of memory); thin the snapshot, or split the site into parts");
}

std::string outOfMemoryMessage(std::size_t nodes) {
  // A dense fit holds the (N+4)^2 system and its factor, a choice also blocks of the
  // inverse: 16 to 32 N^2 bytes (docs/PERFORMANCE.md "Fitting end to end").
  const double mib = 16.0 * double(nodes + 4) * double(nodes + 4) / double(1u << 20);
  char text[240];
  const int used = std::snprintf(text, sizeof text,
                                 "out of memory fitting %zu nodes (a dense fit needs at least %.0f MiB, "
                                 "a choice of the model about twice that",
                                 nodes, mib);
  if (const std::uint64_t limit = addressSpaceLimit(); limit && used > 0 && std::size_t(used) < sizeof text)
    std::snprintf(text + used, sizeof text - std::size_t(used), "; the address-space limit (ulimit -v) is %.0f MiB)",
                  double(limit) / double(1u << 20));
  else if (used > 0 && std::size_t(used) < sizeof text)
    std::snprintf(text + used, sizeof text - std::size_t(used), ")");
  return text;
}

RecommendedFit recommendFit(const FitProblem& problem, const ModelSpec& request, const RecommendOptions& opts) {
  checkFitSize(problem.size());
  const bool local = opts.local || fitsLocally(problem.size());
  const detail::FitThreads plan =
      detail::planFitThreads(problem.size() + 4, request.method, local, opts.ownsBlas, opts.threads);
  RecommendOptions planned = opts;
  planned.threads = plan.candidates;
  // Past the dense limit (or asked): the local fit, its parts chosen on a subset
  // (local_recommended.h).
  if (local) return recommendLocalFit(localNodesOf(problem), request, planned);
  std::optional<detail::ScopedSingleThreadedBlas> singleBlas;
  if (plan.singleThreadedBlas) singleBlas.emplace();
  return detail::recommendDenseFit(problem, request, planned);
}

namespace detail {

RecommendedFit recommendDenseFit(const FitProblem& problem, const ModelSpec& request, const RecommendOptions& opts) {
  RecommendedFit out;
  ModelSpec s = validatedRequest(request);
  const TrackSet* tracks = opts.tracks && !opts.tracks->tracks.empty() ? opts.tracks : nullptr;
  if (s.method == R2Method::Tracks && !tracks) throw FitError("R^2 by tracks needs a tracks file");
  SelectionInfo& rec = out.record;
  rec.method = r2MethodName(s.method);
  rec.objectiveValue = kNaN;
  rec.loocvRms = kNaN;
  rec.threshold = kNaN;
  const bool simpleFixed = s.form.value != ModelForm::Interpolant &&
                           (s.form.fixed() || (s.form.origin == PartOrigin::Chosen && s.method != R2Method::Auto));
  SelectControl control;
  control.progress = opts.progress;
  control.cancel = opts.cancel;
  control.threads = opts.threads;
  if (simpleFixed) fitSimpleAsIs(problem, s, out);
  else if (s.method == R2Method::Auto) chooseModel(problem, s, tracks, opts.units, control, out);
  else fitWithR2Method(problem, s, tracks, opts.computeLoocv, control, out);
  if (out.fit.model.form != ModelForm::Interpolant) {
    out.fit.diagnostics.maxNodeResidual = out.fit.diagnostics.rmsNodeResidual = kNaN;
    out.fit.diagnostics.rcond = kNaN;
  }
  resolvePlane(problem, s, out);
  out.spec = s;
  return out;
}

}  // namespace detail

Calibration makeCalibration(const RecommendedFit& fit, Unit unit, Provenance provenance) {
  Calibration c = makeCalibration(fit.fit, unit, fit.record, std::move(provenance));
  c.spec = fit.spec;
  return c;
}

}  // namespace fieldcal
