// fieldcal-cli trustmap: where to trust a calibration (docs/METHOD.md "The trust map"),
// as a slice through tracker space: the estimated correction error (leave-one-out at the
// nodes, spread by inverse-distance weighting), the distance beyond the nodes' hull and the
// fold flag.
#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "commands.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/runtime/corrector.h"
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
}  // namespace

int cmdTrustmap(int argc, char** argv) {
  return guarded("fieldcal-cli trustmap", kUsage, [&]() -> int {
    std::vector<std::string> files;
    OptionText output, axisText, at, position, cellsText;
    bool json = false;
    CommandLine cl(kUsage);
    cl.positionals(files);
    cl.option("-o,--output", output);
    cl.option("--axis", axisText);
    cl.option("--at", at);
    cl.option("--position", position);
    cl.option("--cells", cellsText);
    cl.flag("--json", json);
    if (!cl.parse(argc, argv, kFirstOption)) return 0;
    if (files.size() != 2) throw UsageError("expected CAL.json SNAPSHOT.csv");
    if (!output || output->empty()) throw UsageError("missing -o MAP.csv");
    const int axis = parseAxis(axisText.value_or("z"));
    const double fraction = numberOption("at", at).value_or(0.5);
    if (!(fraction >= 0.0 && fraction <= 1.0)) throw UsageError("--at must be between 0 and 1");
    if (at && position) throw UsageError("give --at or --position, not both");
    const long cells = integerOption("cells", cellsText).value_or(64);
    if (cells < 2 || cells > 2000) throw UsageError("--cells must be between 2 and 2000");

    const std::string calPath = files[0], snapPath = files[1];
    Calibration cal = readCalibrationFile(calPath);
    Snapshot snap = readSnapshotFile(snapPath);
    convertUnits(snap, cal.unit);
    checkSameNodes(cal, snap, snapPath);

    FitProblem problem(snap.measuredPoints(), snap.truePoints());
    // The calibration's own model, as its specification describes it (the in-plane tail,
    // a simple form).
    ErrorEstimate errors(problem, cal.spec);
    Corrector corrector(cal.model);
    TrustEstimator trust(corrector);
    SliceSpec spec = defaultSliceSpec(problem, axis, fraction, int(cells));
    if (auto v = numberOption("position", position)) spec.position = *v;
    TrustSlice slice = computeTrustSlice(errors, trust, spec);

    std::string csv = "# fieldcal trust map of " + calPath + ": slice " +
                      std::string(1, "xyz"[axis]) + " = " + formatDouble(spec.position) + " " +
                      unitName(cal.unit) + ", " + std::to_string(spec.nu) + " x " +
                      std::to_string(spec.nv) + " samples\n";
    csv += "x,y,z,estimated_error,outside_distance,jacobian_det,fold\n";
    std::size_t outside = 0, folds = 0, inside = 0;
    double maxInside = 0, sumInside = 0;
    for (int iv = 0; iv < spec.nv; ++iv)
      for (int iu = 0; iu < spec.nu; ++iu) {
        const std::size_t i = slice.index(iu, iv);
        const Eigen::Vector3d p = slice.point(iu, iv);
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
          ++outside;
        } else {
          ++inside;
          maxInside = std::max(maxInside, slice.estimatedError[i]);
          sumInside += slice.estimatedError[i];
        }
        if (slice.fold[i]) ++folds;
      }
    writeFileAtomically(*output, csv);

    const char* u = unitName(cal.unit);
    const std::size_t n = slice.estimatedError.size();
    if (json) {
      nlohmann::json j = {{"output", *output},
                          {"units", u},
                          {"axis", std::string(1, "xyz"[axis])},
                          {"position", spec.position},
                          {"samples", n},
                          {"grid", {spec.nu, spec.nv}},
                          {"node_loo_rms", errors.rms()},
                          {"node_loo_max", errors.max()},
                          {"outside_hull", outside},
                          {"in_fold", folds},
                          {"estimated_error_inside_max", maxInside},
                          {"estimated_error_inside_mean", inside ? sumInside / double(inside) : 0.0}};
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("trust map %s: slice %c = %.4g %s, %d x %d samples\n", output->c_str(), "xyz"[axis],
                  spec.position, u, spec.nu, spec.nv);
      std::printf("  leave-one-out error at the nodes: rms %.4g, max %.4g %s\n", errors.rms(),
                  errors.max(), u);
      std::printf("  inside the nodes' hull: %zu samples, estimated error mean %.4g, max %.4g %s\n",
                  inside, inside ? sumInside / double(inside) : 0.0, maxInside, u);
      std::printf("  outside the hull (extrapolated): %zu of %zu samples; in a fold: %zu\n", outside,
                  n, folds);
    }
    return 0;
  });
}

}  // namespace fieldcal::cli
