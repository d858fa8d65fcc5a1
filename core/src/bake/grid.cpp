// The grid over a box (grid.h).
#include "fieldcal/bake/grid.h"

#include <cmath>
#include <string>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal::bake {

Box grow(const Box& box, double margin) {
  Box b = box;
  b.lo.array() -= margin;
  b.hi.array() += margin;
  return b;
}

Grid gridOverBox(const Box& box, double step, std::size_t maxPoints) {
  if (!(std::isfinite(step) && step > 0)) throw Error("the step must be a positive finite number");
  if (!box.lo.allFinite() || !box.hi.allFinite() || (box.hi - box.lo).minCoeff() < 0)
    throw Error("the box to bake is not finite");
  // A step wider than the whole box makes a table of one cell whose far corners lie a step
  // away, possibly light-years off (--step 1e300): nothing a runtime can use, and no error
  // sample falls inside the nodes' hull to say so. Refuse it.
  const double widest = (box.hi - box.lo).maxCoeff();
  if (step > widest)
    throw Error("a step of " + formatDouble(step) + " is wider than the box to bake (its widest side is " +
                formatDouble(widest) + "): the table would be a single cell; use a step of at most " +
                formatDouble(widest / 2) + " for a useful table");
  Grid g;
  g.origin = box.lo;
  g.step = step;
  double total = 1.0;
  for (int a = 0; a < 3; ++a) {
    // Enough points that the last reaches hi (a relative 1e-9 forgives the rounding of a
    // box that is a whole number of steps).
    const double cells = std::ceil((box.hi[a] - box.lo[a]) / step - 1e-9);
    const double points = std::max(2.0, cells + 1.0);
    total *= points;
    if (!(total <= double(maxPoints))) {
      const Eigen::Vector3d ext = box.hi - box.lo;
      // The step that keeps the grid under the cap (the volume's cube root, rounded up).
      const double suggest = std::cbrt(std::max(ext.prod(), 1e-300) / double(maxPoints)) * 1.1;
      throw Error("a step of " + formatDouble(step) + " over a box of " + formatDouble(ext[0]) + " x " +
                  formatDouble(ext[1]) + " x " + formatDouble(ext[2]) + " needs more than the cap of " +
                  std::to_string(maxPoints) + " grid points; use a step of about " +
                  formatDouble(std::round(suggest * 1000) / 1000) + " or more");
    }
    g.dims[a] = int(points);
  }
  return g;
}

}  // namespace fieldcal::bake
