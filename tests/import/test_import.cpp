// The importers on tables written here from the formats' published descriptions, from an
// analytic field whose true points, readings and orientations are known exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/import/import.h"

using namespace fieldcal;
using namespace fieldcal::import;

namespace {

// The analytic site: lattice points (exact binary fractions), a smooth distortion and a
// rotation that varies with position.
Eigen::Vector3d reading(const Eigen::Vector3d& q) {
  return q + Eigen::Vector3d(0.1 * std::sin(q.y() / 7.0), 0.05 * q.x() * q.z() / 100.0, -0.2 + 0.01 * q.x());
}
Eigen::Quaterniond distortion(const Eigen::Vector3d& q) {
  return rotationExp(Eigen::Vector3d(0.01 * q.x() / 30.0, -0.02, 0.03 * q.z() / 25.0));
}

std::string d(double v) { return formatDouble(v); }

std::string expectError(const std::function<void()>& f) {
  // The message, for the caller to look into (printed when a check on it fails).
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

void expectMessage(const std::function<void()>& f, const std::string& want) {
  const std::string got = expectError(f);
  EXPECT_NE(got.find(want), std::string::npos) << "message: " << got << "\nwanted: " << want;
}

// DIM 4 3 2, MIN (0, -8, 5), MAX (30, 8, 25): steps 10, 8, 20 are exact.
const int nx = 4, ny = 3, nz = 2;
const Eigen::Vector3d lo(0, -8, 5), hi(30, 8, 25);
Eigen::Vector3d latticePoint(int i, int jStorage, int k) {
  return lo + Eigen::Vector3d(i * 10.0, jStorage * 8.0, k * 20.0);
}

std::string coviseTable() {
  std::string t = "% a calib.asc written from OpenCOVER's reader\nDIM 4 3 2\nMIN 0 -8 5\nMAX 30 8 25\n";
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Eigen::Vector3d q = latticePoint(i, ny - 1 - j, k);  // row j is lattice y index ny-1-j
        const Eigen::Vector3d p = reading(q);
        const Eigen::Matrix3d m = distortion(q).toRotationMatrix();
        t += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(k) + "  " + d(p.x()) + " " +
             d(p.y()) + " " + d(p.z());
        for (int c = 0; c < 3; ++c)
          for (int r = 0; r < 3; ++r) t += " " + d(m(r, c));  // column by column
        t += "\n";
      }
  return t;
}

}  // namespace

TEST(ImportCovise, EveryNodeFromTheLattice) {
  const Result r = importCovise(coviseTable(), "calib.asc", Options{});
  ASSERT_EQ(r.snapshot.nodes.size(), std::size_t(nx * ny * nz));
  EXPECT_EQ(r.snapshot.unit, Unit::Millimetre);  // OpenCOVER's unit by default
  EXPECT_TRUE(r.snapshot.hasLattice());
  EXPECT_TRUE(r.snapshot.hasOrientation());
  for (const SnapshotNode& n : r.snapshot.nodes) {
    const auto [i, j, k] = *n.ijk;
    const Eigen::Vector3d q = latticePoint(i, ny - 1 - j, k);
    EXPECT_EQ(n.truePos, q) << i << j << k;          // exact: the steps are binary fractions
    EXPECT_EQ(n.measPos, reading(q)) << i << j << k;  // exact: shortest round-trip text
    // meas = M, true = identity: the orientation error G = M^-1, to 1e-12 rad.
    EXPECT_LT(angleBetween(*n.trueQuat, Eigen::Quaterniond::Identity()), 1e-15);
    EXPECT_LT(angleBetween(*n.measQuat, distortion(q)), 1e-12);
  }
}

TEST(ImportCovise, RefusesAReflectionAndAShearedMatrix) {
  std::string t = "DIM 2 2 2\nMIN 0 0 0\nMAX 1 1 1\n";
  for (int n = 0; n < 8; ++n)
    t += std::to_string(n / 4) + " " + std::to_string(n / 2 % 2) + " " + std::to_string(n % 2) + " " +
         std::to_string(n) + " 0 0  1 0 0 0 1 0 0 0 " + (n == 5 ? "-1" : "1") + "\n";
  expectMessage([&] { importCovise(t, "r.asc", {}); }, "r.asc:9:");
  // All identity: positions only, and a note says so.
  std::string id = t;
  id.replace(id.find("0 0 0 -1"), 8, "0 0 0 1");
  const Result r = importCovise(id, "id.asc", {});
  EXPECT_FALSE(r.snapshot.hasOrientation());
  ASSERT_FALSE(r.notes.empty());
}

TEST(ImportVrJuggler, OffsetsAttributesAreTrueTextIsReading) {
  std::string t = "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<CalibrationTable>\n";
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < nz; ++k) truth.push_back(latticePoint(i, 1, k) / 100.0);
  for (const auto& q : truth) {
    const Eigen::Vector3d p = reading(q);
    t += "  <Offset X=\"" + d(q.x()) + "\" Y=\" " + d(q.y()) + "\" Z=\"" + d(q.z()) + "\" Sensor=\"1\">\n    " +
         d(p.x()) + "\n    " + d(p.y()) + "\t" + d(p.z()) + "\n  </Offset>\n";
  }
  t += "  <Alpha X=\"1\" Y=\"2\" Z=\"3\"/>\n</CalibrationTable>\n";
  const Result r = importVrJuggler(t, "table.xml", Options{});
  ASSERT_EQ(r.snapshot.nodes.size(), truth.size());
  EXPECT_EQ(r.snapshot.unit, Unit::Metre);
  EXPECT_FALSE(r.snapshot.hasLattice());
  EXPECT_FALSE(r.snapshot.hasOrientation());
  for (std::size_t n = 0; n < truth.size(); ++n) {
    EXPECT_EQ(r.snapshot.nodes[n].truePos, truth[n]);
    EXPECT_EQ(r.snapshot.nodes[n].measPos, reading(truth[n]));
    EXPECT_EQ(r.snapshot.nodes[n].line, long(4 + 4 * n));
  }
  Options cm;
  cm.units = Unit::Centimetre;
  EXPECT_EQ(importVrJuggler(t, "table.xml", cm).snapshot.unit, Unit::Centimetre);
}

TEST(ImportVrJuggler, RefusesEntitiesAndStrayContent) {
  expectMessage([] { importVrJuggler("<!DOCTYPE x [<!ENTITY a \"b\">]>\n<CalibrationTable/>", "e.xml", {}); },
                "e.xml:1:");
  expectMessage(
      [] {
        importVrJuggler("<CalibrationTable>\n<Offset X=\"1\" Y=\"2\" Z=\"3\">1 2 3</Offset>\nword\n</CalibrationTable>",
                        "s.xml", {});
      },
      "text outside an <Offset> element: 'word'");
  expectMessage(
      [] {
        importVrJuggler("<CalibrationTable>\n<Offset X=\"1\" Y=\"2\" Z=\"3\">1 2 3 4</Offset>\n</CalibrationTable>",
                        "f.xml", {});
      },
      "f.xml:2:1: <Offset> text must be the reading as three numbers");
}

namespace {
std::string fcsvLine(int id, const Eigen::Vector3d& p, double angleDeg, const Eigen::Vector3d& axis,
                     const std::string& label) {
  return std::to_string(id) + "," + d(p.x()) + "," + d(p.y()) + "," + d(p.z()) + "," + d(angleDeg) + "," +
         d(axis.x()) + "," + d(axis.y()) + "," + d(axis.z()) + ",1,1,0," + label + ",,\n";
}
const char* kColumns = "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n";
}  // namespace

TEST(ImportFcsv, MatchedByLabelAcrossCoordinateSystems) {
  // True points in LPS (numeric code 1), readings in RAS, in another order; orientations
  // (always RAS in the file) as angle and axis.
  std::string truth = std::string("# Markups fiducial file version = 4.10\n# CoordinateSystem = 1\n") + kColumns;
  std::string reads = std::string("# Markups fiducial file version = 5.2\n# CoordinateSystem = RAS\n") + kColumns;
  std::vector<Eigen::Vector3d> qs;
  for (int i = 0; i < 5; ++i) qs.push_back(latticePoint(i % 4, i % 3, i % 2) + Eigen::Vector3d(0, 0, i));
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2) / 3.0;
  for (int i = 0; i < 5; ++i) truth += fcsvLine(i, qs[std::size_t(i)], 0, Eigen::Vector3d(0, 0, 1), "P" + std::to_string(i));
  for (int i = 4; i >= 0; --i) {
    const Eigen::Vector3d lps = reading(qs[std::size_t(i)]);
    reads += fcsvLine(i, Eigen::Vector3d(-lps.x(), -lps.y(), lps.z()), 10.0 * i, axis, "P" + std::to_string(i));
  }
  const Result r = importFcsv(truth, "t.fcsv", reads, "r.fcsv", Options{});
  ASSERT_EQ(r.snapshot.nodes.size(), 5u);
  EXPECT_EQ(r.snapshot.unit, Unit::Millimetre);
  ASSERT_TRUE(r.snapshot.hasOrientation());
  for (int i = 0; i < 5; ++i) {
    const SnapshotNode& n = r.snapshot.nodes[std::size_t(i)];
    EXPECT_EQ(n.truePos, qs[std::size_t(i)]);  // true file's order, its system (LPS)
    EXPECT_EQ(n.measPos, reading(qs[std::size_t(i)]));  // converted RAS -> LPS exactly
    // RAS rotation of 10 i degrees about axis, seen in LPS: the half turn about z conjugates it.
    const Eigen::Quaterniond ras(Eigen::AngleAxisd(10.0 * i * M_PI / 180.0, axis));
    const Eigen::Quaterniond rz(0, 0, 0, 1);
    EXPECT_LT(angleBetween(*n.measQuat, rz * ras * rz.conjugate()), 1e-12) << i;
    EXPECT_LT(angleBetween(*n.trueQuat, Eigen::Quaterniond::Identity()), 1e-15);
  }
  // A label in one file only, and a duplicate label, name the file and line.
  std::string missing = reads.substr(0, reads.rfind("\n0,") + 1);  // without P0, the last line
  expectMessage([&] { importFcsv(truth, "t.fcsv", missing, "r.fcsv", {}); }, "t.fcsv:4: label 'P0' has no reading in r.fcsv");
  std::string dup = truth + fcsvLine(9, Eigen::Vector3d(1, 1, 1), 0, Eigen::Vector3d(0, 0, 1), "P2");
  expectMessage([&] { importFcsv(dup, "t.fcsv", reads, "r.fcsv", {}); }, "t.fcsv:9:");
}

TEST(ImportDetect, FromTheContent) {
  EXPECT_EQ(detectFormat(coviseTable()), Format::Covise);
  EXPECT_EQ(detectFormat("\xEF\xBB\xBF  <?xml version=\"1.0\"?><CalibrationTable/>"), Format::VrJuggler);
  EXPECT_EQ(detectFormat(std::string("# Markups fiducial file version = 4.13\n") + kColumns), Format::Fcsv);
  EXPECT_EQ(detectFormat("# units: cm\ntrue_x,true_y,true_z,meas_x,meas_y,meas_z\n"), std::nullopt);
  EXPECT_EQ(detectFormat(""), std::nullopt);
  EXPECT_EQ(parseFormat("covise"), Format::Covise);
  EXPECT_EQ(parseFormat("COVISE"), std::nullopt);
}
