// fieldcal-cli fit: snapshot -> calibration file.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "fit_interrupt.h"
#include "progress_line.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/model/model_options.h"
#include "fieldcal/select/model_select.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/select/recommended_fit.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/snapshot_problem.h"
#include "fieldcal/io/tracks.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli fit SNAPSHOT.csv -o CAL.json [options]\n"
    "\n"
    "Fits the distortion correction to a snapshot and writes a calibration file.\n"
    "With no options it runs the recommended fit (--r2 auto): it scores candidate models\n"
    "by 10-fold cross-validation over the nodes (each node predicted by a fit that never\n"
    "saw it, every parameter tuned inside the training folds) and keeps the one with the\n"
    "smallest held-out mean error. The candidates: hmq on the true points with no tail (the\n"
    "paper), hmq on the displacement with a linear tail (R^2 tuned), r and r3 on the\n"
    "displacement with a linear tail (smoothing tuned), and the simpler models no\n"
    "correction, rigid and affine. When no interpolant beats a simpler model, the simpler\n"
    "one is used and the fit says so (do no harm). Nodes in one plane get the linear tail\n"
    "in their plane.\n"
    "Naming --kernel, --mu, --target or --poly fixes that part of the model (the others\n"
    "default to hmq, displacement, linear) and auto then chooses among the interpolants\n"
    "that agree with it. With --tracks and auto, the candidates are ranked instead by the\n"
    "largest straight-line deviation on the 1st, 3rd, 5th... track of the file (the\n"
    "paper's proposal); the other tracks are held out: judge the calibration on those.\n"
    "\n"
    "options:\n"
    "  -o, --output CAL.json     calibration file to write (replaced atomically)\n"
    "  --model auto|interpolant|none|rigid|affine\n"
    "                            the form of the model (default auto: chosen)\n"
    "  --kernel hmq|rmq|mq|r|r3  basis function (default hmq; mq needs --mu)\n"
    "  --mu M                    multiquadric exponent: phi = (r^2 + R^2)^M\n"
    "  --r2 VALUE|auto|franke|loocv|tracks\n"
    "                            shape parameter R^2 in squared file units, or how to choose it\n"
    "  --tracks TRACKS.csv       straight-line tracks, for --r2 tracks or to choose the model\n"
    "  --target position|displacement\n"
    "                            fit the true points (paper) or the displacement (default)\n"
    "  --poly none|constant|linear|plane\n"
    "                            polynomial tail (default linear; plane: linear in the plane of\n"
    "                            planar nodes, constant along its normal)\n"
    "  --smoothing L             lambda >= 0: fit (A + lambda I) for noisy snapshots\n"
    "                            (default: tuned for r and r3 by auto, else 0)\n"
    "  --selection-rule minimum|1se\n"
    "                            how auto chooses among the scored models (default minimum;\n"
    "                            1se: the simplest within one standard error of the best)\n"
    "  --folds K                 folds of the cross-validation (default 10)\n"
    "  --fold-seed S             seed of the fold assignment (default 1997)\n"
    "  --loocv                   also compute the leave-one-out RMS error of a fixed model\n"
    "                            (--r2 VALUE: O(N^3), skipped unless asked; every choice\n"
    "                            computes it)\n"
    "  --local                   fit the local model (a partition of unity over boxes of a\n"
    "                            few hundred nodes; automatic past 5000 nodes, where the model's\n"
    "                            parts are chosen on the central box's nodes)\n"
    "  --json                    print the fit summary as JSON on stdout\n"
    "\n"
    "While it chooses, the fit shows its progress on one line of stderr when stderr is a\n"
    "terminal. Ctrl-C (SIGINT) or SIGTERM stops it: it exits with 130 or 143 and writes\n"
    "nothing (an existing CAL.json stays as it was).\n";
}  // namespace

namespace {

// ---- parse: the command line as a model specification and the fit's options ----

// What `fit` was asked to do.
struct FitRequest {
  std::string snapshotPath, output;
  OptionText tracksPath;
  ModelSpec spec;  // what is named is the user's, the rest is chosen (model_spec.h)
  bool json = false;
  bool loocv = false;  // --loocv: the leave-one-out figure of a fixed model too
  bool local = false;  // --local: the partition-of-unity fit below the dense limit too
};

// The command line's words, before they are checked. The model options are the core's
// (model_options.h): one translation of them serves this command and the desktop app.
struct FitFlags {
  std::vector<std::string> files;
  OptionText output, tracks;
  ModelOptions model;
  bool json = false, loocv = false, local = false;
};

bool readFitFlags(int argc, char** argv, FitFlags& f) {
  CommandLine cl(kUsage);
  cl.positionals(f.files);
  cl.option("-o,--output", f.output);
  cl.option("--model", f.model.model);
  cl.option("--kernel", f.model.kernel);
  cl.option("--mu", f.model.mu);
  cl.option("--r2", f.model.r2);
  cl.option("--tracks", f.tracks);
  cl.option("--target", f.model.target);
  cl.option("--poly", f.model.poly);
  cl.option("--smoothing", f.model.smoothing);
  cl.option("--selection-rule", f.model.rule);
  cl.option("--folds", f.model.folds);
  cl.option("--fold-seed", f.model.foldSeed);
  cl.flag("--json", f.json);
  cl.flag("--loocv", f.loocv);
  cl.flag("--local", f.local);
  return cl.parse(argc, argv, kFirstOption);
}

// Returns false for --help (printed).
bool parseFit(int argc, char** argv, FitRequest& req) {
  FitFlags f;
  if (!readFitFlags(argc, argv, f)) return false;
  if (f.files.size() != 1) throw UsageError("expected one SNAPSHOT.csv");
  if (!f.output || f.output->empty()) throw UsageError("missing -o CAL.json");
  req.snapshotPath = f.files[0];
  req.output = *f.output;
  req.tracksPath = f.tracks;
  req.json = f.json;
  req.loocv = f.loocv;
  req.local = f.local;
  ModelSpec& spec = req.spec = recommendedSpec();
  if (const std::string refused = applyModelOptions(f.model, spec); !refused.empty())
    throw UsageError(refused);
  if (spec.method == R2Method::Tracks && !f.tracks) throw UsageError("--r2 tracks needs --tracks TRACKS.csv");
  if (f.model.rule && f.tracks)
    throw UsageError("--selection-rule applies to the cross-validated choice; with --tracks the "
                     "smallest track deviation chooses");
  return true;
}

// ---- choose: the recommended fit of the core (recommended_fit.h) ----

struct FitRun {
  Snapshot snapshot;
  std::optional<TrackSet> tracks;
  FitProblem problem;
  RecommendedFit result;
  double seconds = 0;
};

FitRun chooseFitOf(const FitRequest& req, ProgressLine& progress, Snapshot snap);

// Reads the snapshot and fits it. Every error of the fit names the snapshot (core's
// FitError says what is wrong with the nodes, not which file they came from), and running
// out of memory says how much the fit needed.
FitRun chooseFit(const FitRequest& req, ProgressLine& progress) {
  Snapshot snap = readSnapshotFile(req.snapshotPath);
  const std::size_t n = snap.nodes.size();
  try {
    return chooseFitOf(req, progress, std::move(snap));
  } catch (const FitError& e) {
    throw FitError(req.snapshotPath + ": " + e.what(), e.remedy());
  } catch (const std::bad_alloc&) {
    progress.clear();
    throw Error(req.snapshotPath + ": " + outOfMemoryMessage(n));
  }
}

FitRun chooseFitOf(const FitRequest& req, ProgressLine& progress, Snapshot snap) {
  std::optional<TrackSet> tracks;
  if (req.tracksPath) {
    tracks = readTracksFile(*req.tracksPath);
    convertUnits(*tracks, snap.unit);
  }
  auto t0 = std::chrono::steady_clock::now();
  // With orientations the orientation error is fitted too; planar nodes get the tail
  // in their plane (fit.h).
  FitProblem problem = makeFitProblem(snap);
  RecommendOptions options;
  options.tracks = tracks ? &*tracks : nullptr;
  options.units = unitName(snap.unit);
  // A fixed model's leave-one-out figure is an O(N^3) extra that nothing needs to fit it:
  // only on --loocv (the desktop app exports a fixed model without it too).
  options.computeLoocv = req.spec.method != R2Method::Fixed || req.loocv;
  options.cancel = InterruptGuard::cancelFlag();
  if (progress.on()) options.progress = [&progress](const Progress& p) { progress.show(p); };
  // Dense or local (past the dense limit, or --local), and the threads: core's choice
  // (recommended_fit.h). This command runs one fit and nothing else, so it owns BLAS.
  options.local = req.local;
  options.ownsBlas = true;
  RecommendedFit result = recommendFit(problem, req.spec, options);
  progress.clear();
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return FitRun{std::move(snap), std::move(tracks), std::move(problem), std::move(result), seconds};
}

// ---- print: the summary, as JSON or as text ----

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json candidatesJson(const SelectionInfo& info) {
  nlohmann::json cands = nlohmann::json::array();
  for (const auto& c : info.candidates)
    cands.push_back({{"model", c.model}, {"form", c.form}, {"r2", c.r2}, {"smoothing", c.smoothing},
                     {"held_out_mean", num(c.heldOutMean)}, {"held_out_se", num(c.heldOutSe)},
                     {"held_out_p95", num(c.heldOutP95)}, {"held_out_max", num(c.heldOutMax)},
                     {"paired_se", num(c.pairedSe)}, {"loocv_mean", num(c.loocvMean)},
                     {"loocv_rms", num(c.loocvRms)}, {"effective_dof", num(c.effectiveDof)},
                     {"track_deviation", num(c.trackDeviation)}});
  return cands;
}

void printFitJson(const FitRequest& req, const FitRun& run) {
  const ModelSpec& spec = run.result.spec;
  const FitOptions opt = spec.fitOptions();
  const SelectionInfo& info = run.result.record;
  const FitResult& fit = run.result.fit;
  const char* u = unitName(run.snapshot.unit);
  const double h = run.problem.meanNearestNeighbour();
  nlohmann::json j = {{"output", req.output},
                      {"nodes", run.problem.size()},
                      {"units", u},
                      {"model_form", modelFormName(spec.form.value)},
                      {"model", modelName(spec)},
                      {"description", describeSpec(spec, u, h)},
                      {"kernel", opt.kernel.name()},
                      {"mu", opt.kernel.exponent},
                      {"target", targetName(opt.target)},
                      {"poly", polyName(opt.poly)},
                      {"tail_in_plane", spec.tailInPlane},
                      {"smoothing", opt.smoothing},
                      {"r2", opt.r2},
                      {"r_over_h", std::sqrt(opt.r2) / h},
                      {"r2_method", info.method},
                      {"mean_node_spacing", h},
                      {"loocv_rms", num(info.loocvRms)},
                      {"max_node_residual", num(fit.diagnostics.maxNodeResidual)},
                      {"rcond", num(fit.diagnostics.rcond)},
                      {"fell_back", info.fellBack},
                      {"notes", run.result.notes},
                      {"spec", nlohmann::json::parse(modelSpecToJson(spec))},
                      {"seconds", run.seconds}};
  j["candidates"] = candidatesJson(info);
  if (!info.criterion.empty()) {
    j["criterion"] = info.criterion;
    j["selection_rule"] = info.rule;
    j["threshold"] = num(info.threshold);
    j["folds"] = info.folds;
    j["fold_seed"] = info.foldSeed;
    j["chosen_candidate"] = info.chosen;
  }
  std::printf("%s\n", j.dump(2).c_str());
}

void printCandidateTable(const SelectionInfo& info, bool withTracks) {
  std::printf("  model selection by %s (%d folds, seed %llu), rule %s:\n", info.criterion.c_str(),
              info.folds, static_cast<unsigned long long>(info.foldSeed), info.rule.c_str());
  std::printf("    %-26s %-10s %-10s %-9s %-8s %-9s %-9s %-6s%s\n", "model", "R^2", "smoothing",
              "held-out", "+-se", "p95", "max", "dof", withTracks ? " tracks" : "");
  for (std::size_t i = 0; i < info.candidates.size(); ++i) {
    const auto& c = info.candidates[i];
    std::printf("    %-26s %-10.4g %-10.4g %-9.4g %-8.2g %-9.4g %-9.4g %-6.1f", c.model.c_str(), c.r2,
                c.smoothing, c.heldOutMean, c.heldOutSe, c.heldOutP95, c.heldOutMax, c.effectiveDof);
    if (withTracks) std::printf(" %-7.4g", c.trackDeviation);
    std::printf("%s\n", long(i) == info.chosen ? "  <- chosen" : "");
  }
}

void printFitText(const FitRequest& req, const FitRun& run) {
  const ModelSpec& spec = run.result.spec;
  const SelectionInfo& info = run.result.record;
  const FitResult& fit = run.result.fit;
  const char* u = unitName(run.snapshot.unit);
  const double h = run.problem.meanNearestNeighbour();
  for (const std::string& note : run.result.notes) std::fprintf(stderr, "fieldcal-cli fit: %s\n", note.c_str());
  std::printf("fit %s: %zu nodes, units %s, mean node spacing h = %.4g %s\n", req.snapshotPath.c_str(),
              run.problem.size(), u, h, u);
  std::printf("  model: %s\n", describeSpec(spec, u, h).c_str());
  if (!info.candidates.empty()) printCandidateTable(info, run.tracks.has_value());
  for (const std::string& note : run.result.notes) std::printf("  note: %s\n", note.c_str());
  if (spec.form.value == ModelForm::Interpolant && std::isfinite(info.loocvRms))
    std::printf("  leave-one-out RMS error %.4g %s; node residual %.3g; rcond %.3g\n", info.loocvRms, u,
                fit.diagnostics.maxNodeResidual, fit.diagnostics.rcond);
  else if (spec.form.value == ModelForm::Interpolant)
    std::printf("  leave-one-out %s; node residual %.3g; rcond %.3g\n",
                fit.model.local ? "not computed (a local fit)"
                : req.spec.method == R2Method::Fixed && !req.loocv ? "not computed (a fixed model: --loocv computes it)"
                                                                 : "not available (the system is too ill-conditioned)",
                fit.diagnostics.maxNodeResidual, fit.diagnostics.rcond);
  if (fit.model.orientation) std::printf("  orientation error field fitted too (same basis)\n");
  else if (run.problem.hasOrientations())
    std::printf("  orientations pass through uncorrected (%s)\n", modelFormName(spec.form.value));
  std::printf("  wrote %s (%.3f s)\n", req.output.c_str(), run.seconds);
}

}  // namespace

int cmdFit(int argc, char** argv) {
  return guarded("fieldcal-cli fit", kUsage, [&]() -> int {
    FitRequest req;
    if (!parseFit(argc, argv, req)) return 0;
    const InterruptGuard interrupt;
    ProgressLine progress("fieldcal-cli fit");
    std::optional<FitRun> chosen;
    try {
      chosen.emplace(chooseFit(req, progress));
    } catch (const FitCancelled&) {
      progress.clear();
      std::fprintf(stderr, "fieldcal-cli fit: interrupted; %s was not written\n", req.output.c_str());
      return InterruptGuard::exitCode();
    }
    const FitRun& run = *chosen;
    if (!writeUnlessInterrupted(makeCalibration(run.result, run.snapshot.unit,
                                                makeProvenance(req.snapshotPath, run.snapshot.sha256)),
                                req.output)) {
      std::fprintf(stderr, "fieldcal-cli fit: interrupted; %s was not written\n", req.output.c_str());
      return InterruptGuard::exitCode();
    }
    if (req.json) printFitJson(req, run);
    else printFitText(req, run);
    return 0;
  });
}

}  // namespace fieldcal::cli
