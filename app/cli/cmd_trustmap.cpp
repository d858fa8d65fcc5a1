// fieldcal-cli trustmap: where to trust a calibration (docs/METHOD.md "The trust map"),
// as a slice through tracker space: the estimated correction error (leave-one-out at the
// nodes, spread by inverse-distance weighting), the distance beyond the nodes' hull and the
// fold flag.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
#include "fieldcal/runtime/reading_checks.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/select/trust_map.h"

namespace fieldcal::cli {

namespace {
const char* kUsage =
    "usage: fieldcal-cli trustmap CAL.json SNAPSHOT.csv -o MAP.csv [options]\n"
    "\n"
    "Samples a plane slice through tracker space and writes, per sample, the estimated\n"
    "correction error (the leave-one-out error of the calibration's model at the nodes,\n"
    "interpolated by inverse-distance weighting of the 8 nearest nodes), how far the point\n"
    "lies outside the nodes' convex hull (0 inside: beyond it the correction extrapolates),\n"
    "the determinant of the correction's Jacobian and whether the point is in a fold (the\n"
    "correction is not one-to-one there). SNAPSHOT.csv must be the snapshot the calibration\n"
    "was fitted to (the leave-one-out errors need its nodes). Prints a summary.\n"
    "\n"
    "options:\n"
    "  -o, --output MAP.csv  slice to write: x,y,z,estimated_error,outside_distance,\n"
    "                        jacobian_det,fold (replaced atomically)\n"
    "  --axis x|y|z          the slice is normal to this axis (default z)\n"
    "  --at F                position along the axis, as a fraction 0..1 of the nodes'\n"
    "                        bounding box padded by one node spacing (default 0.5)\n"
    "  --position V          or as a coordinate in the calibration's units\n"
    "  --cells N             samples along the slice's longer side, 2..2000 (default 64)\n"
    "  --json                print the summary as JSON\n";

int parseAxis(const std::string& s) {
  if (s == "x") return 0;
  if (s == "y") return 1;
  if (s == "z") return 2;
  throw UsageError("--axis must be x, y or z (got '" + s + "')");
}

// The calibration must come from this snapshot: same number of nodes, centres equal to
// its measured points (to the file's rounding).
void checkSameNodes(const Calibration& cal, const Snapshot& snap, const std::string& path) {
  const auto& centres = cal.model.centers;
  if (centres.size() != snap.nodes.size())
    throw InputError(path, 0, 0,
                     "has " + std::to_string(snap.nodes.size()) + " nodes but the calibration has " +
                         std::to_string(centres.size()) + " centres: it was not fitted from this snapshot");
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const double tol = 1e-9 * std::max(1.0, centres[i].cwiseAbs().maxCoeff());
    if ((centres[i] - snap.nodes[i].measPos).cwiseAbs().maxCoeff() > tol)
      throw InputError(path, snap.nodes[i].line, 0,
                       "node " + std::to_string(i + 1) +
                           " is not at the calibration's centre: the calibration was not fitted from this snapshot");
  }
}

struct TrustmapArgs {
  std::string calPath, snapPath, output;
  int axis = 2;
  double fraction = 0.5;
  std::optional<double> position;
  int cells = 64;
  bool json = false;
};

// Parses the command line; false after -h/--help.
bool parseTrustmapArgs(int argc, char** argv, TrustmapArgs& a) {
  std::vector<std::string> files;
  OptionText output, axisText, at, position, cellsText;
  CommandLine cl(kUsage);
  cl.positionals(files);
  cl.option("-o,--output", output);
  cl.option("--axis", axisText);
  cl.option("--at", at);
  cl.option("--position", position);
  cl.option("--cells", cellsText);
  cl.flag("--json", a.json);
  if (!cl.parse(argc, argv, kFirstOption)) return false;
  if (files.size() != 2) throw UsageError("expected CAL.json SNAPSHOT.csv");
  if (!output || output->empty()) throw UsageError("missing -o MAP.csv");
  a.axis = parseAxis(axisText.value_or("z"));
  a.fraction = numberOption("at", at).value_or(0.5);
  if (!(a.fraction >= 0.0 && a.fraction <= 1.0)) throw UsageError("--at must be between 0 and 1");
  if (at && position) throw UsageError("give --at or --position, not both");
  const long cells = integerOption("cells", cellsText).value_or(64);
  if (cells < 2 || cells > 2000) throw UsageError("--cells must be between 2 and 2000");
  a.cells = int(cells);
  a.position = numberOption("position", position);
  a.calPath = files[0];
  a.snapPath = files[1];
  a.output = *output;
  return true;
}

// What the summary reports of a slice.
struct SliceSummary {
  std::size_t outside = 0, folds = 0, inside = 0;
  double maxInside = 0, sumInside = 0;
  double meanInside() const { return inside ? sumInside / double(inside) : 0.0; }
};

// The slice as CSV (docs/FORMATS.md), counting what the summary reports on the way.
std::string sliceCsv(const TrustSlice& slice, const SliceSpec& spec, const std::string& calPath,
                     Unit unit, SliceSummary& sum) {
  std::string csv = "# fieldcal trust map of " + calPath + ": slice " + std::string(1, "xyz"[spec.axis]) +
                    " = " + formatDouble(spec.position) + " " + unitName(unit) + ", " +
                    std::to_string(spec.nu) + " x " + std::to_string(spec.nv) + " samples\n";
  csv += "x,y,z,estimated_error,outside_distance,jacobian_det,fold\n";
  for (int iv = 0; iv < spec.nv; ++iv)
    for (int iu = 0; iu < spec.nu; ++iu) {
      const std::size_t i = slice.index(iu, iv);
      const Eigen::Vector3d p = slice.point(iu, iv);
      // Never NaN with success: a sample whose figures are not finite fails the command.
      if (!std::isfinite(slice.estimatedError[i]) || !std::isfinite(slice.outsideDistance[i]) ||
          !std::isfinite(slice.jacobianDet[i]))
        throw Error("the trust map is not finite at (" + formatDouble(p[0]) + ", " + formatDouble(p[1]) + ", " +
                    formatDouble(p[2]) + ") " + unitName(unit) + ": the slice lies too far from the calibration");
      for (int k = 0; k < 3; ++k) {
        appendDouble(csv, p[k]);
        csv += ',';
      }
      appendDouble(csv, slice.estimatedError[i]);
      csv += ',';
      appendDouble(csv, slice.outsideDistance[i]);
      csv += ',';
      appendDouble(csv, slice.jacobianDet[i]);
      csv += slice.fold[i] ? ",1\n" : ",0\n";
      if (slice.outsideDistance[i] > 0) {
        ++sum.outside;
      } else {
        ++sum.inside;
        sum.maxInside = std::max(sum.maxInside, slice.estimatedError[i]);
        sum.sumInside += slice.estimatedError[i];
      }
      if (slice.fold[i]) ++sum.folds;
    }
  return csv;
}

void printSummary(const TrustmapArgs& a, const SliceSpec& spec, const ErrorEstimate& errors,
                  std::size_t samples, const SliceSummary& sum, Unit unit) {
  const char* u = unitName(unit);
  if (a.json) {
    nlohmann::json j = {{"output", a.output},
                        {"units", u},
                        {"axis", std::string(1, "xyz"[a.axis])},
                        {"position", spec.position},
                        {"samples", samples},
                        {"grid", {spec.nu, spec.nv}},
                        {"node_loo_rms", errors.rms()},
                        {"node_loo_max", errors.max()},
                        {"outside_hull", sum.outside},
                        {"in_fold", sum.folds},
                        {"estimated_error_inside_max", sum.maxInside},
                        {"estimated_error_inside_mean", sum.meanInside()}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("trust map %s: slice %c = %.4g %s, %d x %d samples\n", a.output.c_str(), "xyz"[a.axis],
              spec.position, u, spec.nu, spec.nv);
  std::printf("  leave-one-out error at the nodes: rms %.4g, max %.4g %s\n", errors.rms(), errors.max(), u);
  std::printf("  inside the nodes' hull: %zu samples, estimated error mean %.4g, max %.4g %s\n", sum.inside,
              sum.meanInside(), sum.maxInside, u);
  std::printf("  outside the hull (extrapolated): %zu of %zu samples; in a fold: %zu\n", sum.outside,
              samples, sum.folds);
}
}  // namespace

int cmdTrustmap(int argc, char** argv) {
  return guarded("fieldcal-cli trustmap", kUsage, [&]() -> int {
    TrustmapArgs a;
    if (!parseTrustmapArgs(argc, argv, a)) return 0;
    Calibration cal = readCalibrationFile(a.calPath);
    Snapshot snap = readSnapshotFile(a.snapPath);
    convertUnits(snap, cal.unit);
    checkSameNodes(cal, snap, a.snapPath);

    FitProblem problem(snap.measuredPoints(), snap.truePoints());
    // The calibration's own model, as its specification describes it (the in-plane tail,
    // a simple form).
    ErrorEstimate errors(problem, cal.spec);
    Corrector corrector(cal.model);
    TrustEstimator trust(corrector);
    SliceSpec spec = defaultSliceSpec(problem, a.axis, a.fraction, a.cells);
    if (a.position) {
      // A slice beyond any tracker's range (reading_checks.h) is no place a reading comes
      // from; at 1e300 the Jacobian's finite differences were NaN.
      if (!(std::abs(*a.position) <= maxReadingCoordinate(cal.unit)))
        throw UsageError("--position " + formatDouble(*a.position) + " " + unitName(cal.unit) +
                         " is beyond any tracker's range (|coordinate| over 1e6 m, " +
                         formatDouble(maxReadingCoordinate(cal.unit)) + " " + unitName(cal.unit) + ")");
      spec.position = *a.position;
    }
    TrustSlice slice = computeTrustSlice(errors, trust, spec);

    SliceSummary sum;
    writeFileAtomically(a.output, sliceCsv(slice, spec, a.calPath, cal.unit, sum));
    printSummary(a, spec, errors, slice.estimatedError.size(), sum, cal.unit);
    return 0;
  });
}

}  // namespace fieldcal::cli
