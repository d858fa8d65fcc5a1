// Baked tables (fieldcal/bake): the grid, the values of each format against the model
// evaluated independently (Model::evaluate, the scalar reference, not the Corrector the
// baker samples), and the interpolation error against closed forms.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "fieldcal/bake/field.h"
#include "fieldcal/bake/grid.h"
#include "fieldcal/bake/interpolation_error.h"
#include "fieldcal/bake/table.h"
#include "fieldcal/bake/writers.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/model/model.h"
#include "fieldcal/quality/reading_quality.h"
#include "fieldcal/runtime/corrector.h"

using namespace fieldcal;
using namespace fieldcal::bake;
using Eigen::Vector3d;

namespace {

// A correction given as a function, trusted inside a box.
class AnalyticField final : public Field {
 public:
  AnalyticField(std::function<Vector3d(const Vector3d&)> f, Box trust) : f_(std::move(f)), trust_(trust) {}
  void correct(const double* in, double* out, std::size_t n, unsigned) const override {
    for (std::size_t i = 0; i < n; ++i) {
      const Vector3d r = f_(Vector3d(in[3 * i], in[3 * i + 1], in[3 * i + 2]));
      for (int a = 0; a < 3; ++a) out[3 * i + a] = r[a];
    }
  }
  Eigen::Matrix3d rotation(const Vector3d&) const override { return Eigen::Matrix3d::Identity(); }
  bool hasOrientation() const override { return false; }
  bool trusted(const Vector3d& p) const override {
    const double eps = 1e-9;
    return (p.array() >= trust_.lo.array() - eps).all() && (p.array() <= trust_.hi.array() + eps).all();
  }

 private:
  std::function<Vector3d(const Vector3d&)> f_;
  Box trust_;
};

Box cube(double lo, double hi) { return {Vector3d::Constant(lo), Vector3d::Constant(hi)}; }

// A model with zero kernel coefficients: f(p) = p + c + L^T p (an affine correction), over
// a random cloud of centres in [0, 100]^3 with the cube's corners (so the hull is the cube).
Model affineModel(bool withOrientation) {
  Model m;
  m.form = ModelForm::Interpolant;
  m.kernel = Kernel::polyharmonic(1);
  m.target = Target::Displacement;
  m.poly = PolyTail::Linear;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 100);
  for (int c = 0; c < 8; ++c) m.centers.push_back(Vector3d(c & 1 ? 100 : 0, c & 2 ? 100 : 0, c & 4 ? 100 : 0));
  for (int i = 0; i < 40; ++i) m.centers.push_back(Vector3d(u(rng), u(rng), u(rng)));
  m.coefficients.assign(m.centers.size(), Vector3d::Zero());
  m.polyCoefficients.row(0) << 3.0, -2.0, 1.5;
  m.polyCoefficients.row(1) << 0.02, 0.01, -0.015;
  m.polyCoefficients.row(2) << -0.01, 0.03, 0.005;
  m.polyCoefficients.row(3) << 0.004, -0.02, 0.01;
  if (withOrientation) {
    OrientationModel o;
    o.reference = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Vector3d(1, 2, 3).normalized()));
    o.coefficients.assign(m.centers.size(), Vector3d::Zero());
    o.polyCoefficients.row(1) << 0.001, 0.0, -0.002;  // G varies with the position
    o.polyCoefficients.row(3) << 0.0, 0.0015, 0.0;
    m.orientation = o;
  }
  return m;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST(BakeGrid, CoversTheBoxAndRefusesPastTheCap) {
  Grid g = gridOverBox(cube(0, 10), 1.0);
  EXPECT_EQ(g.dims, (std::array<int, 3>{11, 11, 11}));
  EXPECT_EQ(g.upper(), Vector3d::Constant(10));
  g = gridOverBox({Vector3d(0, 0, 0), Vector3d(10.5, 0.2, 3)}, 1.0);
  EXPECT_EQ(g.dims, (std::array<int, 3>{12, 2, 4}));  // the last point at or beyond hi; >= 2 per axis
  EXPECT_GE(g.upper()[0], 10.5);
  try {
    gridOverBox(cube(0, 1000), 1.0);  // 1001^3 points
    FAIL() << "expected the cap";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cap of 1000000"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gridOverBox(cube(0, 1), 0.0), Error);
  EXPECT_THROW(gridOverBox(cube(0, 1), std::nan("")), Error);
  EXPECT_THROW(formatGrid(Format::VrJuggler, cube(0, 5), 2.0, 0), Error);  // step 1 only
  EXPECT_THROW(formatGrid(Format::VrJuggler, cube(0, 20), 1.0, 0), Error);  // > 15 x 10 x 15
  EXPECT_THROW(formatGrid(Format::Covise, cube(0, 5), 5.0, 0), Error);      // < 3 per axis
  g = formatGrid(Format::VrJuggler, {Vector3d(0.2, -1.5, 2.7), Vector3d(5.1, 3.2, 9.9)}, 1.0, 0.0);
  EXPECT_EQ(g.origin, Vector3d(0, -2, 2));  // integer corners
  EXPECT_EQ(g.upper(), Vector3d(6, 4, 10));
}

// The trusted test is TrustEstimator's outsideDistance == 0 (the same hull).
TEST(BakeField, TrustedIsInsideTheNodesHull) {
  Model m = affineModel(false);
  Corrector c(m);
  CorrectorField f(c);
  TrustEstimator trust(c);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20, 120);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    Vector3d p(u(rng), u(rng), u(rng));
    EXPECT_EQ(f.trusted(p), trust.assess(p.data()).outsideDistance == 0.0) << p.transpose();
    inside += f.trusted(p);
  }
  EXPECT_GT(inside, 500);
  EXPECT_LT(inside, 1500);
}

// An affine correction is reproduced exactly by trilinear interpolation and by OpenCOVER's
// cell scheme (its cells are parallelepipeds): the error is rounding only.
TEST(BakeError, AffineCalibrationHasNoInterpolationError) {
  Model m = affineModel(false);
  Corrector c(m);
  CorrectorField cf(c);
  Frame frame;
  frame.scale = 10.0;  // cm -> mm
  FrameField field(cf, frame);
  const Box readings = {frame.toOut(Vector3d::Zero()), frame.toOut(Vector3d::Constant(100))};
  for (Format format : {Format::Mha, Format::Covise}) {
    Box box = readings;
    if (format == Format::Covise) {  // the corrected corners' box
      box.lo = box.hi = field.correct(readings.lo);
      for (int k = 0; k < 8; ++k) {
        Vector3d corner(k & 1 ? 1000 : 0, k & 2 ? 1000 : 0, k & 4 ? 1000 : 0);
        Vector3d t = field.correct(corner);
        box.lo = box.lo.cwiseMin(t);
        box.hi = box.hi.cwiseMax(t);
      }
    }
    const Grid grid = formatGrid(format, box, 100.0, 0.0);
    const Table table = bakeTable(format, grid, field, 2);
    const InterpolationError err = estimateError(table, field, readings, 2);
    std::printf("%s affine: %zu samples, max %.3g mm\n", formatName(format), err.samples, err.max);
    EXPECT_GT(err.samples, 1000u) << formatName(format);
    EXPECT_LT(err.max, 1e-9) << formatName(format);  // mm, over a 1000 mm box
  }
}

// f(p) = p + (a x^2, b y^2, c z^2): trilinear interpolation is exact along the axes a
// component does not depend on, and linear interpolation of a x^2 over a step h errs by
// a h^2 t (1 - t) at the fraction t of the step. At the 7 samples of a cell (offsets 0 or
// 1/2) the error is (h^2 / 4) (a [tx = 1/2], b [ty = 1/2], c [tz = 1/2]): largest at the
// centre, h^2/4 |(a, b, c)|, and each axis is at 1/2 in 4 of the 7 samples, so the RMS is
// h^2/4 |(a, b, c)| sqrt(4/7). Halving h divides both by exactly 4.
TEST(BakeError, QuadraticFieldHasTheClosedFormTrilinearError) {
  const double a = 0.003, b = -0.002, c = 0.001;
  AnalyticField f([&](const Vector3d& p) { return Vector3d(p.x() + a * p.x() * p.x(), p.y() + b * p.y() * p.y(), p.z() + c * p.z() * p.z()); },
                  cube(0, 120));
  FrameField field(f, Frame{});
  double previous = 0;
  for (double h : {20.0, 10.0, 5.0}) {
    const Grid grid = formatGrid(Format::Mha, cube(0, 120), h, 0.0);
    const Table table = bakeTable(Format::Mha, grid, field, 2);
    const InterpolationError err = estimateError(table, field, cube(0, 120), 2);
    const double expectMax = h * h / 4 * Vector3d(a, b, c).norm();
    EXPECT_EQ(err.samples, std::size_t(7 * std::pow(120 / h, 3)));
    EXPECT_NEAR(err.max, expectMax, 1e-12 * expectMax + 1e-13) << h;
    EXPECT_NEAR(err.rms, expectMax * std::sqrt(4.0 / 7.0), 1e-9 * expectMax) << h;
    if (previous > 0) {
      EXPECT_NEAR(previous / err.max, 4.0, 1e-9);
    }
    previous = err.max;
  }
}

// A smooth non-polynomial field: halving the step cuts both estimators' errors by about 4
// (second order). Tolerance: the ratio within [3.5, 4.5] for trilinear, [3, 5] for
// OpenCOVER's scheme (its cells are only approximately parallelepipeds).
TEST(BakeError, HalvingTheStepCutsTheErrorByAboutFour) {
  const double amp = 8.0, len = 150.0;
  AnalyticField f(
      [&](const Vector3d& p) {
        return Vector3d(p.x() + amp * std::sin(p.y() / len + 0.3), p.y() + amp * std::cos(p.z() / len) * std::sin(p.x() / len),
                        p.z() + amp * std::sin((p.x() + p.y()) / len));
      },
      cube(0, 400));
  FrameField field(f, Frame{});
  for (Format format : {Format::Mha, Format::Covise}) {
    double previousMax = 0, previousRms = 0;
    for (double h : {40.0, 20.0, 10.0}) {
      Box box = cube(0, 400);
      if (format == Format::Covise) box = {Vector3d::Constant(10), Vector3d::Constant(390)};  // inside the image
      const Grid grid = formatGrid(format, box, h, 0.0);
      const Table table = bakeTable(format, grid, field, 2);
      // Covise: compare well inside the table (OpenCOVER's nearest-row search is not local
      // at its border cells).
      const Box readings = format == Format::Covise ? Box{Vector3d::Constant(60), Vector3d::Constant(340)} : cube(0, 400);
      const InterpolationError err = estimateError(table, field, readings, 2);
      ASSERT_GT(err.samples, 0u);
      std::printf("%s h %g: %zu samples, max %.4g, rms %.4g\n", formatName(format), h, err.samples, err.max, err.rms);
      if (previousMax > 0) {
        const double lo = format == Format::Mha ? 3.5 : 3.0, hi = format == Format::Mha ? 4.5 : 5.0;
        EXPECT_GE(previousRms / err.rms, lo) << formatName(format) << " h " << h;
        EXPECT_LE(previousRms / err.rms, hi) << formatName(format) << " h " << h;
        EXPECT_GE(previousMax / err.max, lo - 0.5) << formatName(format) << " h " << h;
        EXPECT_LE(previousMax / err.max, hi + 0.5) << formatName(format) << " h " << h;
      }
      previousMax = err.max;
      previousRms = err.rms;
    }
  }
}

// calib.asc: the grid is the true points (j counted from MAX down), each row the reading
// that the model corrects to its point (checked with Model::evaluate to 1e-9 mm), and the
// rotation G there, row-major, such that OpenCOVER's correction of an orientation R,
// B^T R with B the inverse of the row-major matrix (VRTracker::interpolate), is G R.
TEST(BakeCovise, RowsAreTheReadingsOfTheTruePointsAndG) {
  Model m = affineModel(true);
  Corrector c(m);
  CorrectorField cf(c);
  Frame frame;
  frame.scale = 10.0;
  FrameField field(cf, frame);
  const Grid grid = formatGrid(Format::Covise, {Vector3d::Constant(100), Vector3d(900, 800, 700)}, 100.0, 0.0);
  const Table table = bakeTable(Format::Covise, grid, field, 2);
  const std::string text = coviseCalibAsc(table, "a test\nunits: mm");
  const auto ls = lines(text);
  ASSERT_GE(ls.size(), 5u + grid.count());
  EXPECT_EQ(ls[0], "% a test");
  EXPECT_EQ(ls[1], "% units: mm");
  int nx, ny, nz;
  double mn[3], mx[3];
  ASSERT_EQ(std::sscanf(ls[2].c_str(), "DIM %d %d %d", &nx, &ny, &nz), 3);
  ASSERT_EQ(std::sscanf(ls[3].c_str(), "MIN %lf %lf %lf", &mn[0], &mn[1], &mn[2]), 3);
  ASSERT_EQ(std::sscanf(ls[4].c_str(), "MAX %lf %lf %lf", &mx[0], &mx[1], &mx[2]), 3);
  EXPECT_EQ(nx, 9);
  EXPECT_EQ(ny, 8);
  EXPECT_EQ(nz, 7);
  std::size_t rows = 0;
  for (std::size_t l = 5; l < ls.size(); ++l) {
    int i, j, k;
    double v[12];
    ASSERT_EQ(std::sscanf(ls[l].c_str(), "%d %d %d %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &i, &j, &k, &v[0],
                          &v[1], &v[2], &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10], &v[11]),
              15);
    // OpenCOVER: true point = MIN + (i, ny-1-j, k) * (MAX - MIN) / (n - 1).
    const Vector3d truePoint(mn[0] + i * (mx[0] - mn[0]) / (nx - 1), mn[1] + (ny - 1 - j) * (mx[1] - mn[1]) / (ny - 1),
                             mn[2] + k * (mx[2] - mn[2]) / (nz - 1));
    const Vector3d reading(v[0], v[1], v[2]);
    const Vector3d corrected = 10.0 * m.evaluate(reading / 10.0);
    EXPECT_LT((corrected - truePoint).norm(), 1e-9) << ls[l];
    Eigen::Matrix3d o;
    o << v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11];
    const Eigen::Matrix3d g = m.evaluateRotation(reading / 10.0).toRotationMatrix();
    EXPECT_LT((o - g).norm(), 1e-12) << ls[l];
    // VRTracker: trans_basis[r] solves M a = e_r with M's columns the 3 triples of the row
    // (so M = O^T), i.e. B = O^-1; with OSG's row vectors the corrected rotation is B^T R.
    const Eigen::Matrix3d bt = o.inverse().transpose();
    EXPECT_LT((bt - g).norm(), 1e-12);
    ++rows;
  }
  EXPECT_EQ(rows, grid.count());
}

// calibration.table: "xmin xmax ymin ymax zmin zmax", then x outermost, z innermost,
// "x y z  f(x, y, z)"; the values are the model's (exactly: formatDouble round-trips, and
// Model::evaluate agrees with the Corrector within 1e-12 relative).
TEST(BakeVrJuggler, RowsAreTheCorrectedGridPoints) {
  Model m = affineModel(false);
  Corrector c(m);
  CorrectorField cf(c);
  Frame frame;
  frame.scale = 1.0 / 30.48;  // cm -> ft
  FrameField field(cf, frame);
  const Grid grid = formatGrid(Format::VrJuggler, {frame.toOut(Vector3d::Zero()), frame.toOut(Vector3d::Constant(100))}, 1.0, 0.0);
  EXPECT_EQ(grid.dims, (std::array<int, 3>{5, 5, 5}));  // 0 .. 4 ft over 3.28 ft
  const Table table = bakeTable(Format::VrJuggler, grid, field, 2);
  std::istringstream in(vrJugglerTable(table));
  double lim[6];
  for (double& v : lim) in >> v;
  EXPECT_EQ(lim[0], 0);
  EXPECT_EQ(lim[1], 4);
  std::size_t rows = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) {
        double x, y, z, cx, cy, cz;
        ASSERT_TRUE(in >> x >> y >> z >> cx >> cy >> cz);
        EXPECT_EQ(Vector3d(x, y, z), Vector3d(lim[0] + i, lim[2] + j, lim[4] + k));
        const Vector3d expect = m.evaluate(Vector3d(x, y, z) * 30.48) / 30.48;
        EXPECT_LT((Vector3d(cx, cy, cz) - expect).norm(), 1e-12 * (1 + expect.norm()));
        ++rows;
      }
  double extra;
  EXPECT_FALSE(in >> extra);
  EXPECT_EQ(rows, 125u);
}

// The .mha header and payload (the VTK reader test reads it back through VTK).
TEST(BakeMha, HeaderAndLittleEndianDoubles) {
  Model m = affineModel(false);
  Corrector c(m);
  CorrectorField cf(c);
  Frame frame;
  frame.scale = 10.0;
  frame.sign = Vector3d(-1, -1, 1);  // LPS
  FrameField field(cf, frame);
  const Box box = {Vector3d(-1000, -1000, 0), Vector3d(0, 0, 1000)};
  const Grid grid = formatGrid(Format::Mha, box, 250.0, 0.0);
  const Table table = bakeTable(Format::Mha, grid, field, 1);
  const std::string bytes = metaImage(table);
  const std::size_t end = bytes.find("ElementDataFile = LOCAL\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_NE(header.find("ObjectType = Image\nNDims = 3\n"), std::string::npos);
  EXPECT_NE(header.find("DimSize = 5 5 5\n"), std::string::npos);
  EXPECT_NE(header.find("Offset = -1000 -1000 0\n"), std::string::npos);
  EXPECT_NE(header.find("ElementSpacing = 250 250 250\n"), std::string::npos);
  EXPECT_NE(header.find("ElementNumberOfChannels = 3\n"), std::string::npos);
  EXPECT_NE(header.find("ElementType = MET_DOUBLE\n"), std::string::npos);
  const std::size_t data = end + std::string("ElementDataFile = LOCAL\n").size();
  ASSERT_EQ(bytes.size() - data, 125u * 3 * 8);
  // Point (1, 2, 3): LPS (-750, -500, 750) = tracker (75, 50, 75) cm.
  const std::size_t n = grid.index(1, 2, 3);
  double v[3];
  for (int a = 0; a < 3; ++a) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) bits |= std::uint64_t(std::uint8_t(bytes[data + 24 * n + 8 * a + b])) << (8 * b);
    std::memcpy(&v[a], &bits, 8);
  }
  const Vector3d p(75, 50, 75);
  const Vector3d d = 10.0 * (m.evaluate(p) - p);
  EXPECT_NEAR(v[0], -d[0], 1e-10);
  EXPECT_NEAR(v[1], -d[1], 1e-10);
  EXPECT_NEAR(v[2], d[2], 1e-10);
}

// An inversion that cannot succeed (a correction that maps everything to one plane) is
// refused with the grid point, and nothing is returned.
TEST(BakeCovise, RefusesWhereTheCorrectionCannotBeInverted) {
  AnalyticField f([](const Vector3d& p) { return Vector3d(p.x(), p.y(), 0.0); }, cube(0, 100));
  FrameField field(f, Frame{});
  const Grid grid = formatGrid(Format::Covise, cube(0, 100), 25.0, 0.0);
  try {
    bakeTable(Format::Covise, grid, field, 1);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot invert the correction at the true point"), std::string::npos) << e.what();
  }
}
