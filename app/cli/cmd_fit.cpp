// fieldcal-cli fit: snapshot -> calibration file.
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/calibration.h"
#include "fieldcal/fit.h"
#include "fieldcal/io_util.h"
#include "fieldcal/model_select.h"
#include "fieldcal/r2_select.h"
#include "fieldcal/snapshot.h"
#include "fieldcal/snapshot_problem.h"
#include "fieldcal/tracks.h"
#include "fieldcal/version.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli fit SNAPSHOT.csv -o CAL.json [options]\n"
    "\n"
    "Fits the distortion correction to a snapshot and writes a calibration file.\n"
    "With no options it uses the recommended automatic fit (--r2 auto): it tries the\n"
    "kernels hmq, r3, r, rmq on the displacement with a linear tail, r3 and r smoothed\n"
    "(lambda = 1, 2, 3, 5, 10 x phi(h) for r3, 1 x phi(h) for r; h the node spacing), and\n"
    "the paper's hmq on the true points, tunes R^2 by leave-one-out cross-validation, scores\n"
    "each by the error at the interior nodes of fits that leave out one interior lattice\n"
    "plane at a time (snapshots with i,j,k; else by the leave-one-out error over the\n"
    "interior nodes, those not on the nodes' hull), and keeps the smoothest (fewest\n"
    "effective degrees of freedom) within one standard error of the best score\n"
    "(--selection-rule minimum: the best score itself).\n"
    "Naming --kernel, --mu, --target or --poly fixes that\n"
    "part of the model (defaults hmq, displacement, linear) and auto then only tunes R^2.\n"
    "With --tracks and auto, the candidates are ranked instead by the largest straight-line\n"
    "deviation on the 1st, 3rd, 5th... track of the file (the paper's proposal); the\n"
    "other tracks are held out: judge the calibration on those.\n"
    "\n"
    "options:\n"
    "  -o, --output CAL.json     calibration file to write (replaced atomically)\n"
    "  --kernel hmq|rmq|mq|r|r3  basis function (default hmq; mq needs --mu)\n"
    "  --mu M                    multiquadric exponent: phi = (r^2 + R^2)^M\n"
    "  --r2 VALUE|auto|franke|loocv|tracks\n"
    "                            shape parameter R^2 in squared file units, or how to choose it\n"
    "  --tracks TRACKS.csv       straight-line tracks, for --r2 tracks\n"
    "  --target position|displacement\n"
    "                            fit the true points (paper) or the displacement (default)\n"
    "  --poly none|constant|linear\n"
    "                            polynomial tail (default linear)\n"
    "  --smoothing L             lambda >= 0: fit (A + lambda I) for noisy snapshots (default 0)\n"
    "  --selection-rule 1se|minimum\n"
    "                            how auto chooses among the scored models (default 1se)\n"
    "  --json                    print the fit summary as JSON on stdout\n";
}  // namespace

std::string utcNowIso8601() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

int cmdFit(int argc, char** argv) {
  return guarded("fieldcal-cli fit", kUsage, [&]() -> int {
    Args args(argc, argv, kFirstOption,
              {{"output", true, "o"}, {"kernel", true, ""}, {"mu", true, ""}, {"r2", true, ""},
               {"tracks", true, ""}, {"target", true, ""}, {"poly", true, ""},
               {"smoothing", true, ""}, {"selection-rule", true, ""}, {"json", false, ""}});
    if (printHelpIfAsked(args, kUsage)) return 0;
    if (args.positionals().size() != 1) throw UsageError("expected one SNAPSHOT.csv");
    auto output = args.value("output");
    if (!output || output->empty()) throw UsageError("missing -o CAL.json");

    FitOptions opt;  // the recommended defaults
    std::optional<double> mu = args.number("mu");
    std::string kernelName = args.valueOr("kernel", mu ? "mq" : "hmq");
    auto kernel = Kernel::parse(kernelName, mu);
    if (!kernel)
      throw UsageError("invalid --kernel '" + kernelName + "'" +
                       (mu ? " with --mu " + formatDouble(*mu) +
                                 " (hmq is mu=0.5, rmq mu=-0.5; integer mu >= 0 is not allowed)"
                           : " (expected hmq, rmq, mq with --mu, r or r3)"));
    opt.kernel = *kernel;
    if (auto t = args.value("target")) {
      auto p = parseTarget(*t);
      if (!p) throw UsageError("invalid --target '" + *t + "' (expected position or displacement)");
      opt.target = *p;
    }
    if (auto t = args.value("poly")) {
      auto p = parsePoly(*t);
      if (!p) throw UsageError("invalid --poly '" + *t + "' (expected none, constant or linear)");
      opt.poly = *p;
    } else if (opt.kernel.minimumPolyDegree() > int(opt.poly)) {
      opt.poly = PolyTail::Linear;
    }
    if (auto s = args.number("smoothing")) {
      if (*s < 0) throw UsageError("--smoothing must be >= 0");
      opt.smoothing = *s;
    }
    SelectionRule rule = SelectionRule::OneStandardError;
    if (auto r = args.value("selection-rule")) {
      auto p = parseSelectionRule(*r);
      if (!p) throw UsageError("invalid --selection-rule '" + *r + "' (expected 1se or minimum)");
      rule = *p;
    }
    R2Method method = R2Method::Auto;
    std::string r2Text = args.valueOr("r2", "auto");
    if (auto m = parseR2Method(r2Text)) {
      method = *m;
    } else {
      double v = 0;
      if (!parseDouble(r2Text, v) || v <= 0)
        throw UsageError("invalid --r2 '" + r2Text + "' (a positive number, auto, franke, loocv or tracks)");
      method = R2Method::Fixed;
      opt.r2 = v;
    }

    const std::string& path = args.positionals()[0];
    Snapshot snap = readSnapshotFile(path);
    std::optional<TrackSet> tracks;
    if (auto t = args.value("tracks")) {
      tracks = readTracksFile(*t);
      convertUnits(*tracks, snap.unit);
    }
    if (method == R2Method::Tracks && !tracks) throw UsageError("--r2 tracks needs --tracks TRACKS.csv");
    if (args.has("selection-rule") && tracks)
      throw UsageError("--selection-rule applies to the leave-one-out choice; with --tracks the "
                       "smallest track deviation chooses");

    const bool modelGiven = args.has("kernel") || args.has("mu") || args.has("target") || args.has("poly");
    auto t0 = std::chrono::steady_clock::now();
    // With orientations the orientation error is fitted too (DESIGN §2); with i,j,k the
    // model selection leaves out whole lattice planes.
    FitProblem problem = makeFitProblem(snap);
    SelectionInfo info;
    R2Selection sel;
    std::optional<double> selectedLoocv;  // known already when the model was selected
    std::optional<std::size_t> chosenCandidate;
    std::string heldOut;
    if (method == R2Method::Auto && !modelGiven) {
      ModelSelection ms;
      if (tracks) {
        auto [choose, report] = splitTracks(*tracks);
        ms = selectModelByTracks(problem, choose, defaultModelCandidates(problem, opt.smoothing));
        for (const auto& t : report.tracks) heldOut += (heldOut.empty() ? "" : ",") + t.name;
        std::string used;
        for (const auto& t : choose.tracks) used += (used.empty() ? "" : ",") + t.name;
        std::fprintf(stderr, "fieldcal-cli fit: model chosen on tracks %s; held out for evaluation: %s\n",
                     used.c_str(), heldOut.empty() ? "(none)" : heldOut.c_str());
      } else {
        ms = selectModel(problem, defaultModelCandidates(problem, opt.smoothing), rule);
      }
      sel.objectiveName = ms.criterion;
      sel.objective = ms.score;
      opt = ms.best;
      sel.r2 = opt.r2;
      selectedLoocv = ms.loocvRms;
      chosenCandidate = ms.chosen;
      info = selectionRecord(ms, tracks.has_value());
    } else {
      sel = selectR2(problem, opt, method, tracks ? &*tracks : nullptr);
    }
    opt.r2 = sel.r2;
    FitResult fit = problem.fit(opt);
    double loocv = selectedLoocv ? *selectedLoocv : loocvObjective(problem, opt);
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    info.method = r2MethodName(method);
    info.objective = sel.objectiveName;
    info.objectiveValue = sel.objective;
    info.loocvRms = loocv;
    Provenance prov{path, snap.sha256, utcNowIso8601(), kVersion};
    Calibration cal = makeCalibration(fit, snap.unit, info, prov);
    writeCalibrationFile(cal, *output);

    const char* u = unitName(snap.unit);
    double h = problem.meanNearestNeighbour();
    if (args.flag("json")) {
      nlohmann::json j = {{"output", *output},
                          {"nodes", problem.size()},
                          {"units", u},
                          {"kernel", opt.kernel.name()},
                          {"mu", opt.kernel.exponent},
                          {"target", targetName(opt.target)},
                          {"poly", polyName(opt.poly)},
                          {"smoothing", opt.smoothing},
                          {"r2", opt.r2},
                          {"r_over_h", std::sqrt(opt.r2) / h},
                          {"r2_method", info.method},
                          {"mean_node_spacing", h},
                          {"loocv_rms", loocv},
                          {"max_node_residual", fit.diagnostics.maxNodeResidual},
                          {"rcond", fit.diagnostics.rcond},
                          {"seconds", seconds}};
      nlohmann::json cands = nlohmann::json::array();
      auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
      for (const auto& c : info.candidates)
        cands.push_back({{"model", c.model}, {"r2", c.r2}, {"smoothing", c.smoothing},
                         {"loocv_rms", num(c.loocvRms)}, {"loocv_interior_rms", num(c.loocvInteriorRms)},
                         {"track_deviation", num(c.trackDeviation)},
                         {"effective_dof", num(c.effectiveDof)},
                         {"plane_out_rms", num(c.planeOutRms)}});
      j["candidates"] = cands;
      if (!info.criterion.empty()) {
        j["criterion"] = info.criterion;
        j["selection_rule"] = info.rule;
        j["threshold"] = num(info.threshold);
        j["chosen_candidate"] = *chosenCandidate;
      }
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("fit %s: %zu nodes, units %s, mean node spacing h = %.4g %s\n", path.c_str(),
                  problem.size(), u, h, u);
      std::printf("  kernel %s (mu %g), target %s, polynomial %s, smoothing %g\n",
                  opt.kernel.name().c_str(), opt.kernel.exponent, targetName(opt.target),
                  polyName(opt.poly), opt.smoothing);
      if (opt.kernel.usesR2())
        std::printf("  R^2 = %.6g %s^2 (R/h = %.3g), chosen by %s\n", opt.r2, u,
                    std::sqrt(opt.r2) / h, info.method.c_str());
      if (!info.candidates.empty()) {
        std::printf("  model selection by %s, rule %s (threshold %.4g %s):\n", info.criterion.c_str(),
                    info.rule.c_str(), info.threshold, u);
        std::printf("    %-24s %-10s %-10s %-9s %-9s %-9s %-6s%s\n", "model", "R^2", "smoothing", "loocv",
                    "interior", "planes", "dof", tracks ? " tracks" : "");
        for (std::size_t i = 0; i < info.candidates.size(); ++i) {
          const auto& c = info.candidates[i];
          std::printf("    %-24s %-10.4g %-10.4g %-9.4g %-9.4g %-9.4g %-6.1f", c.model.c_str(), c.r2,
                      c.smoothing, c.loocvRms, c.loocvInteriorRms, c.planeOutRms, c.effectiveDof);
          if (tracks) std::printf(" %-7.4g", c.trackDeviation);
          std::printf("%s\n", i == *chosenCandidate ? "  <- chosen" : "");
        }
      }
      std::printf("  leave-one-out RMS error %.4g %s; node residual %.3g; rcond %.3g\n", loocv, u,
                  fit.diagnostics.maxNodeResidual, fit.diagnostics.rcond);
      if (fit.model.orientation) std::printf("  orientation error field fitted too (same basis)\n");
      std::printf("  wrote %s (%.3f s)\n", output->c_str(), seconds);
    }
    return 0;
  });
}

}  // namespace fieldcal::cli
