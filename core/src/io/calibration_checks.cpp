// The checks of a loaded calibration's mapping: its scales cannot be inflated by the file,
// and the mapping (global or per box) reproduces the node values recorded at fit time.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fieldcal/base/io_util.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/io/calibration.h"
#include "fieldcal/model/local_fit.h"
#include "fieldcal/runtime/corrector.h"
#include "io/calibration_reader.h"
#include "io/local_calibration.h"

namespace fieldcal::detail {

namespace {

std::string vecText(const Eigen::Vector3d& v) {
  return "[" + formatDouble(v.x()) + ", " + formatDouble(v.y()) + ", " + formatDouble(v.z()) + "]";
}

// The quartile q (0..1) of `v` (linear interpolation; v is reordered).
double quantile(std::vector<double>& v, double q) {
  const double pos = q * double(v.size() - 1);
  const std::size_t lo = std::size_t(std::floor(pos));
  std::nth_element(v.begin(), v.begin() + long(lo), v.end());
  const double a = v[lo];
  if (lo + 1 >= v.size()) return a;
  const double b = *std::min_element(v.begin() + long(lo) + 1, v.end());
  return a + (pos - double(lo)) * (b - a);
}

}  // namespace

// Before the node check: the figures its tolerance is made of, and what the mapping can
// reach, come from quantities the file cannot inflate (issue 16), or the file is refused:
//  - the scale is the centres' own box and the node values' spread (never the stated
//    `bounds`, which must be the centres' box up to rounding; the stated
//    `mean_node_spacing` is checked likewise, after the mapping: checkNodeSpacing);
//  - a centre may not lie far beyond the rest: the box is at most 1000 times the diagonal
//    of the centres' interquartile box, so one moved centre cannot widen the scale;
//  - a node value may not move its node by more than 1000 times the box (no tracker's
//    distortion is larger than the site);
//  - R^2 is at most 1e6 times the box's squared diagonal: the fit's R^2 search ends at
//    100 h^2 (h, the node spacing, is below the diagonal), and a fixed R^2 beyond that makes
//    the multiquadric matrix numerically constant (rcond below the fit's 1e-17 refusal);
//  - the sum of |c_i| phi over the box, the largest any correction inside it can add, is
//    finite and at most 1e17 N times the scale: the fit refuses rcond below 1e-17, so
//    |c| <= 1e17 |node values| / |matrix| and each |c_i| phi(d) <= 1e17 times the scale.
// nodeVerificationTolerance then caps the rounding allowed at 1e-6 of that scale.
void checkScales(const Reader& rd, const Calibration& c, std::size_t n) {
  const Model& m = c.model;
  Eigen::Vector3d lo = m.centers.front(), hi = lo;
  for (const auto& p : m.centers) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double diagonal = (hi - lo).norm();
  if (!std::isfinite(diagonal)) rd.fail("'centers' span more than a double can hold: the file is corrupt");
  const double extent = std::max(1.0, diagonal);
  Eigen::Vector3d iqr;
  std::vector<double> axis(n);
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < n; ++i) axis[i] = m.centers[i][a];
    iqr[a] = quantile(axis, 0.75) - quantile(axis, 0.25);
  }
  if (diagonal > 1000.0 * std::max(iqr.norm(), 1e-3))
    rd.fail("'centers' span " + formatDouble(diagonal) + " " + unitName(c.unit) + " but their middle half only " +
            formatDouble(iqr.norm()) + ": a centre lies far from all others (the file was altered)");
  const double slack = 1e-9 * extent;
  if (!((c.boundsMin - lo).cwiseAbs().maxCoeff() <= slack) || !((c.boundsMax - hi).cwiseAbs().maxCoeff() <= slack))
    rd.fail("'bounds' (min " + vecText(c.boundsMin) + ", max " + vecText(c.boundsMax) +
            ") are not the box of the centres (min " + vecText(lo) + ", max " + vecText(hi) +
            "): the file was altered");
  Eigen::Vector3d vlo = c.nodeValues.front(), vhi = vlo;
  for (std::size_t i = 0; i < n; ++i) {
    const double moved = (c.nodeValues[i] - m.centers[i]).norm();
    if (!(moved <= 1000.0 * extent))
      rd.fail("'node_values[" + std::to_string(i) + "]' moves its node by " + formatDouble(moved) + " " +
              unitName(c.unit) + ", more than 1000 times the centres' extent (" + formatDouble(extent) +
              "): not a correction of this site");
    vlo = vlo.cwiseMin(c.nodeValues[i]), vhi = vhi.cwiseMax(c.nodeValues[i]);
  }
  const double scale = std::max(extent, (vhi - vlo).norm());
  if (m.kernel.usesR2() && !(m.r2 <= 1e6 * extent * extent))
    rd.fail("'r2' " + formatDouble(m.r2) + " " + unitName(c.unit) + "^2 is beyond what a fit produces (at most 1e6 " +
            "times the centres' squared diagonal, " + formatDouble(1e6 * extent * extent) + "): the file was altered");
  const double cap = 1e17 * double(n) * scale;
  auto reach = [&](const std::vector<Eigen::Vector3d>& coefficients, const std::string& field) {
    const double phi = std::max(std::abs(m.kernel(0.0, m.r2)), std::abs(m.kernel(diagonal * diagonal, m.r2)));
    double sum = 0;
    for (const auto& a : coefficients) sum += a.cwiseAbs().maxCoeff() * phi;
    if (!(sum <= cap))
      rd.fail("'" + field + "' are beyond what a fit can produce (the sum of |coefficient| times the kernel over " +
              "the box is " + formatDouble(sum) + ", more than 1e17 node_count times the node values' scale " +
              formatDouble(scale) + "): the file was altered");
  };
  reach(m.coefficients, "coefficients");
  if (m.local)
    for (std::size_t b = 0; b < m.local->boxes.size(); ++b)
      reach(m.local->boxes[b].coefficients, "local.boxes[" + std::to_string(b) + "].coefficients");
}

// The recorded node spacing h is the centres' own, as the bounds are: recomputed, it must
// agree up to rounding. Checked after the mapping, so that an altered centre is reported
// as a mapping that does not reproduce its nodes.
void checkNodeSpacing(const Reader& rd, const Calibration& c) {
  const double h = meanNearestNeighbourDistance(c.model.centers);
  if (!(std::abs(c.meanNodeSpacing - h) <= 1e-9 * std::max(h, 1e-300)))
    rd.fail("'mean_node_spacing' " + formatDouble(c.meanNodeSpacing) + " is not the centres' mean nearest-neighbour " +
            "distance (" + formatDouble(h) + "): the file was altered");
}

void verifyNodeValues(const Reader& rd, const Calibration& c, std::size_t n) {
  const Model& m = c.model;
  // The mapping must reproduce the values recorded at fit time: this catches altered
  // coefficients, centres, R^2, kernel or tail, and a loader that would evaluate
  // differently from the fitter (a table read back with another convention would otherwise
  // correct silently wrong).
  Corrector corrector(m);
  double tol = nodeVerificationTolerance(c);
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d got = corrector.correct(m.centers[i]);
    double err = (got - c.nodeValues[i]).norm();
    if (!(err <= tol))
      rd.fail("the mapping does not reproduce its node values (node " + std::to_string(i + 1) +
              " is off by " + formatDouble(err) + " " + unitName(c.unit) +
              "): coefficients, centres or R^2 were altered, or the file is corrupt");
  }
  if (m.orientation) {
    // Rotation vectors are O(1) rad; rounding of the direct sum stays far below 1e-8 rad.
    const double angleTol = 1e-8;
    for (std::size_t i = 0; i < n; ++i) {
      double err = angleBetween(m.evaluateRotation(m.centers[i]), c.nodeRotations[i]);
      if (!(err <= angleTol))
        rd.fail("the orientation mapping does not reproduce its node values (node " + std::to_string(i + 1) +
                " is off by " + formatDouble(err) + " rad): the file was altered or is corrupt");
    }
  }
}

// Each box's interpolant must reproduce its node values, as a global model's must.
void verifyLocalBoxes(const Reader& rd, const Calibration& c) {
  const Model& m = c.model;
  const double extent = detail::centresExtent(m);
  for (std::size_t b = 0; b < m.local->boxes.size(); ++b) {
    const LocalBox& box = m.local->boxes[b];
    const double tol = detail::localBoxTolerance(m, b, extent);
    for (std::size_t k = 0; k < box.nodes.size(); ++k) {
      const Eigen::Vector3d& p = m.centers[box.nodes[k]];
      const double err = (evaluateLocalBox(m, b, p) - box.nodeValues[k]).norm();
      if (!(err <= tol))
        rd.fail("box " + std::to_string(b) + " of the local model does not reproduce its node values (node " +
                std::to_string(box.nodes[k] + 1) + " is off by " + formatDouble(err) + " " + unitName(c.unit) +
                "): the file was altered or is corrupt");
      if (m.orientation) {
        const double e = (evaluateLocalBoxRotation(m, b, p) - box.rotationNodeValues[k]).norm();
        if (!(e <= 1e-8))
          rd.fail("box " + std::to_string(b) + " of the local model does not reproduce its orientation node values (node " +
                  std::to_string(box.nodes[k] + 1) + " is off by " + formatDouble(e) + " rad): the file was altered or is corrupt");
      }
    }
  }
}

}  // namespace fieldcal::detail
