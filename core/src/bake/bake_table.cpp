// Sampling the correction on a format's grid (table.h).
#include "fieldcal/bake/table.h"

#include <Eigen/LU>

#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/parallel.h"

namespace fieldcal::bake {

const char* formatName(Format format) { return nameOf(kFormatNames, format, "?"); }
std::optional<Format> parseFormat(std::string_view text) { return parseName(kFormatNames, text); }

namespace {
Box boundsOf(const std::vector<Eigen::Vector3d>& points, const Frame& frame) {
  Box b;
  b.lo = b.hi = frame.toOut(points.front());
  for (const auto& p : points) {
    const Eigen::Vector3d q = frame.toOut(p);
    b.lo = b.lo.cwiseMin(q);
    b.hi = b.hi.cwiseMax(q);
  }
  return b;
}

std::string dimsText(const Grid& g) {
  return std::to_string(g.dims[0]) + " x " + std::to_string(g.dims[1]) + " x " + std::to_string(g.dims[2]);
}
}  // namespace

Box trustedBox(const Calibration& calibration, Format format, const Frame& frame) {
  if (format == Format::Covise && !calibration.nodeValues.empty()) return boundsOf(calibration.nodeValues, frame);
  return boundsOf({calibration.boundsMin, calibration.boundsMax}, frame);
}

Grid formatGrid(Format format, const Box& box, double step, double margin) {
  if (!(std::isfinite(margin) && margin >= 0)) throw Error("the margin must be a finite number >= 0");
  Box grown = grow(box, margin);
  if (format == Format::VrJuggler) {
    if (!(std::abs(step - 1.0) <= 1e-9))
      throw Error("a VR Juggler 1.0 calibration.table has one point per unit of the file (aFlock::positionCorrect "
                  "steps by 1): the step must be 1 in the table's units (e.g. --units ft --step 1), got " +
                  formatDouble(step));
    grown.lo = grown.lo.array().floor();
    grown.hi = grown.hi.array().ceil();
    Grid g = gridOverBox(grown, 1.0);
    for (int a = 0; a < 3; ++a)
      if (g.dims[a] > kVrJugglerMaxDims[a])
        throw Error("VR Juggler 1.0 holds at most 15 x 10 x 15 points (CalStruct in aFlock.h) and this box needs " +
                    dimsText(g) + ": use larger units (--units ft) or a smaller --margin");
    return g;
  }
  Grid g = gridOverBox(grown, step);
  if (format == Format::Covise)
    for (int a = 0; a < 3; ++a)
      if (g.dims[a] < kCoviseMinDim)
        throw Error("OpenCOVER refuses a calib.asc with fewer than 3 points per axis and this step gives " +
                    dimsText(g) + ": use a smaller --step");
  return g;
}

std::optional<Eigen::Vector3d> invertAt(const FrameField& field, const Eigen::Vector3d& t, double tolerance) {
  Eigen::Vector3d r = t - (field.correct(t) - t);
  Eigen::Vector3d res = field.correct(r) - t;
  for (int it = 0; it < 50; ++it) {
    if (!res.allFinite()) return std::nullopt;
    if (res.norm() <= tolerance) return r;
    const double h = 1e-6 * (1.0 + r.cwiseAbs().maxCoeff());
    Eigen::Matrix3d J;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d up = r, down = r;
      up[a] += h;
      down[a] -= h;
      J.col(a) = (field.correct(up) - field.correct(down)) / (2 * h);
    }
    Eigen::FullPivLU<Eigen::Matrix3d> lu(J);
    if (!lu.isInvertible() || !(std::abs(J.determinant()) > 1e-12)) return std::nullopt;
    const Eigen::Vector3d delta = lu.solve(res);
    // Damped: halve the step while it does not reduce the residual.
    double scale = 1.0;
    Eigen::Vector3d next = r - delta, nextRes = field.correct(next) - t;
    for (int k = 0; k < 20 && !(nextRes.norm() < res.norm()); ++k) {
      scale *= 0.5;
      next = r - scale * delta;
      nextRes = field.correct(next) - t;
    }
    if (!(nextRes.norm() < res.norm())) return res.norm() <= tolerance ? std::optional<Eigen::Vector3d>(r) : std::nullopt;
    r = next;
    res = nextRes;
  }
  if (res.norm() <= tolerance) return r;
  return std::nullopt;
}

Table bakeTable(Format format, const Grid& grid, const FrameField& field, unsigned threads) {
  Table t;
  t.format = format;
  t.grid = grid;
  const std::size_t n = grid.count();
  std::vector<Eigen::Vector3d> points(n);
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) points[grid.index(i, j, k)] = grid.point(i, j, k);
  std::atomic<std::size_t> outside{0};

  if (format != Format::Covise) {
    t.values = field.correct(points, threads);
    if (format == Format::Mha)
      for (std::size_t i = 0; i < n; ++i) t.values[i] -= points[i];
    parallelForRanges(n, {threads, kBakeGrain}, [&](std::size_t b, std::size_t e) {
      std::size_t count = 0;
      for (std::size_t i = b; i < e; ++i) count += field.trusted(points[i]) ? 0 : 1;
      outside += count;
    });
    t.outsideHull = outside;
    return t;
  }

  // Covise: the grid is in true space; each row's reading is f^-1 of its grid point.
  t.values.resize(n);
  t.rotations.assign(n, Eigen::Matrix3d::Identity());
  const double extent = (grid.upper() - grid.origin).cwiseAbs().maxCoeff();
  std::atomic<std::size_t> firstFailure{std::numeric_limits<std::size_t>::max()};
  parallelForRanges(n, {threads, kBakeGrain}, [&](std::size_t b, std::size_t e) {
    std::size_t count = 0;
    for (std::size_t i = b; i < e && firstFailure == std::numeric_limits<std::size_t>::max(); ++i) {
      const double tolerance = 1e-11 * (extent + points[i].cwiseAbs().maxCoeff());
      auto r = invertAt(field, points[i], tolerance);
      if (!r) {
        std::size_t expected = std::numeric_limits<std::size_t>::max();
        firstFailure.compare_exchange_strong(expected, i);
        return;
      }
      t.values[i] = *r;
      if (field.hasOrientation()) t.rotations[i] = field.rotation(*r);
      count += field.trusted(*r) ? 0 : 1;
    }
    outside += count;
  });
  if (firstFailure != std::numeric_limits<std::size_t>::max()) {
    const std::size_t i = firstFailure;
    const Eigen::Vector3d p = points[i];
    throw Error("cannot invert the correction at the true point (" + formatDouble(p[0]) + ", " + formatDouble(p[1]) +
                ", " + formatDouble(p[2]) +
                "): no reading is corrected to it (the correction folds there, or it is far outside the nodes); "
                "a calib.asc needs f^-1 at every grid point: bake a smaller box (--margin 0) or check the "
                "calibration with fieldcal-cli trustmap");
  }
  t.outsideHull = outside;
  return t;
}

}  // namespace fieldcal::bake
