// COVISE / OpenCOVER calib.asc, as OpenCOVER's tracker reads it
// (VRTracker::readInterpolationFile; the COVISE module ReadCalib reads it the same way):
//
//   % comment                         ('%' in the first column)
//   DIM nx ny nz                      lattice size
//   MIN x y z                         first and last lattice point
//   MAX x y z
//   i j k  px py pz  m0 m1 m2  m3 m4 m5  m6 m7 m8      one row per lattice node
//
// The row's p is the tracker's reading at node (i,j,k); the true point is the lattice
// point, x = MIN.x + i (MAX.x - MIN.x)/(nx - 1), y = MIN.y + (ny - 1 - j) (MAX.y -
// MIN.y)/(ny - 1) (OpenCOVER stores row j at lattice j' = ny - 1 - j), z = MIN.z + k
// (MAX.z - MIN.z)/(nz - 1). The nine numbers are a 3x3 matrix M given column by column
// (OpenCOVER solves M a = e with m0..m2, m3..m5, m6..m8 as M's columns, and its Calibrate
// plugin records the sensor's axes there): the orientation the tracker reported at the
// node while the sensor was aligned with the room's axes. OpenCOVER corrects an
// orientation R to M^-1 R. fieldcal imports it as meas = M, true = identity, so its
// orientation error G = R_true R_meas^T = M^-1 is the same correction.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/base/unit_names.h"
#include "fieldcal/import/import.h"
#include "fieldcal/import/text_util.h"

namespace fieldcal::import {

namespace {
constexpr long kMaxPerAxis = 1000;
constexpr long kMaxNodes = 4000000;
// |M^T M - I| entries and |det M - 1| up to this are a rotation written with limited
// digits; the matrix is then replaced by the nearest rotation.
constexpr double kRotationTolerance = 1e-3;

struct Header {
  std::array<long, 3> dim{{0, 0, 0}};
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  long dimLine = 0, minLine = 0, maxLine = 0;
  bool complete() const { return dimLine && minLine && maxLine; }
};

Eigen::Vector3d threeNumbers(const std::vector<Token>& t, const std::string& source, long line,
                             const std::string& key) {
  if (t.size() != 4)
    throw InputError(source, line, t.front().column,
                     key + " needs three numbers, got " + std::to_string(t.size() - 1));
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a)
    v[a] = numberAt(t[std::size_t(a) + 1].text, source, line, t[std::size_t(a) + 1].column,
                    key + " " + "xyz"[a]);
  return v;
}

Eigen::Quaterniond rotationOf(const double o[9], const std::string& source, long line, long column) {
  Eigen::Matrix3d m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m(r, c) = o[3 * c + r];  // m0..m2 is the first column
  const double orth = (m.transpose() * m - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  const double det = m.determinant();
  if (!(orth <= kRotationTolerance) || !(std::abs(det - 1.0) <= kRotationTolerance)) {
    throw InputError(source, line, column,
                     "the orientation matrix is not a rotation (max |M^T M - I| = " +
                         formatDouble(orth) + ", det = " + formatDouble(det) + "; tolerance " +
                         formatDouble(kRotationTolerance) + ")");
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d nearest = svd.matrixU() * svd.matrixV().transpose();
  Eigen::Quaterniond q(nearest);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}
}  // namespace

namespace {

// What the reader has seen so far of one calib.asc.
struct CoviseParse {
  explicit CoviseParse(const std::string& s) : source(s) {}
  const std::string& source;
  Header h;
  std::optional<Unit> fileUnit;
  long unitLine = 0;
  std::vector<std::array<double, 9>> matrices;
  std::vector<long> matrixColumns;
  Snapshot snap;
  std::map<std::array<int, 3>, long> seen;
  long lastLine = 0;

  void unitComment(const TextLine& line);
  void headerLine(const TextLine& line, const std::vector<Token>& t, const std::string& key);
  void row(const TextLine& line, const std::vector<Token>& t, const std::string& key);
  void checkComplete() const;
};

// "% units: cm", fieldcal's own extension (OpenCOVER skips every '%' line); other '%'
// lines are comments.
void CoviseParse::unitComment(const TextLine& line) {
  const std::string_view body = trimBlanks(line.text.substr(1));
  if (lowerCase(body.substr(0, 6)) != "units:") return;
  const std::string_view value = trimBlanks(body.substr(6));
  fileUnit = parseUnit(value);
  if (!fileUnit)
    throw InputError(source, line.number, 0,
                     "unknown units '" + std::string(value) + "' (" + namesList(kUnitNames, ", ") + ")");
  unitLine = line.number;
}

void CoviseParse::headerLine(const TextLine& line, const std::vector<Token>& t, const std::string& key) {
  if (key == "dim") {
    if (h.dimLine)
      throw InputError(source, line.number, 1, "second DIM (first on line " + std::to_string(h.dimLine) + ")");
    if (t.size() != 4)
      throw InputError(source, line.number, 1, "DIM needs three integers nx ny nz, got " + std::to_string(t.size() - 1));
    for (std::size_t a = 0; a < 3; ++a) {
      long v = 0;
      if (!parseInt(t[a + 1].text, v) || v < 2 || v > kMaxPerAxis)
        throw InputError(source, line.number, t[a + 1].column,
                         std::string("DIM ") + "xyz"[a] + " must be an integer from 2 to " +
                             std::to_string(kMaxPerAxis) + ", got '" + std::string(t[a + 1].text) + "'");
      h.dim[a] = v;
    }
    if (h.dim[0] * h.dim[1] * h.dim[2] > kMaxNodes)
      throw InputError(source, line.number, 1, "DIM gives more than " + std::to_string(kMaxNodes) + " nodes");
    h.dimLine = line.number;
  } else if (key == "min" || key == "max") {
    long& where = key == "min" ? h.minLine : h.maxLine;
    if (where)
      throw InputError(source, line.number, 1,
                       "second " + std::string(t.front().text) + " (first on line " + std::to_string(where) + ")");
    (key == "min" ? h.min : h.max) = threeNumbers(t, source, line.number, key == "min" ? "MIN" : "MAX");
    where = line.number;
  } else {
    throw InputError(source, line.number, 1,
                     "expected DIM, MIN or MAX before the rows, got '" + std::string(t.front().text.substr(0, 40)) + "'");
  }
  if (h.complete())
    for (int a = 0; a < 3; ++a)
      if (!(h.max[a] > h.min[a]))
        throw InputError(source, h.maxLine, 0, std::string("MAX ") + "xyz"[a] + " must be greater than MIN " + "xyz"[a]);
}

// A row: i j k px py pz m0..m8.
void CoviseParse::row(const TextLine& line, const std::vector<Token>& t, const std::string& key) {
  if (key == "dim" || key == "min" || key == "max")
    throw InputError(source, line.number, 1, "second " + std::string(t.front().text) + " after the header");
  if (t.size() != 15)
    throw InputError(source, line.number, t.size() > 15 ? t[15].column : 0,
                     "a row is 'i j k  px py pz  m0 .. m8' (15 numbers), got " + std::to_string(t.size()));
  std::array<int, 3> ijk{};
  for (std::size_t a = 0; a < 3; ++a) {
    long v = 0;
    if (!parseInt(t[a].text, v) || v < 0 || v >= h.dim[a])
      throw InputError(source, line.number, t[a].column,
                       std::string("lattice index ") + "ijk"[a] + " must be an integer from 0 to " +
                           std::to_string(h.dim[a] - 1) + " (DIM on line " + std::to_string(h.dimLine) + "), got '" +
                           std::string(t[a].text) + "'");
    ijk[a] = int(v);
  }
  if (auto [it, fresh] = seen.emplace(ijk, line.number); !fresh)
    throw InputError(source, line.number, 1,
                     "duplicate lattice index (" + std::to_string(ijk[0]) + "," + std::to_string(ijk[1]) + "," +
                         std::to_string(ijk[2]) + ") also on line " + std::to_string(it->second));
  SnapshotNode n;
  n.line = line.number;
  n.ijk = ijk;
  for (std::size_t a = 0; a < 3; ++a)
    n.measPos[long(a)] =
        numberAt(t[3 + a].text, source, line.number, t[3 + a].column, std::string("reading p") + "xyz"[a]);
  std::array<double, 9> o{};
  for (std::size_t e = 0; e < 9; ++e)
    o[e] = numberAt(t[6 + e].text, source, line.number, t[6 + e].column, "orientation m" + std::to_string(e));
  const std::array<double, 3> steps{{double(ijk[0]), double(h.dim[1] - 1 - ijk[1]), double(ijk[2])}};
  for (std::size_t a = 0; a < 3; ++a) {
    const long ax = long(a);
    n.truePos[ax] = h.min[ax] + steps[a] * ((h.max[ax] - h.min[ax]) / double(h.dim[a] - 1));
  }
  snap.nodes.push_back(std::move(n));
  matrices.push_back(o);
  matrixColumns.push_back(t[6].column);
}

// The header is complete and DIM's every node has its row.
void CoviseParse::checkComplete() const {
  if (!h.complete()) {
    std::string missing;
    if (!h.dimLine) missing += " DIM";
    if (!h.minLine) missing += " MIN";
    if (!h.maxLine) missing += " MAX";
    throw InputError(source, lastLine, 0, "truncated header: no" + missing + " line");
  }
  const long expected = h.dim[0] * h.dim[1] * h.dim[2];
  if (long(snap.nodes.size()) == expected) return;
  std::array<int, 3> first{{0, 0, 0}};
  bool found = false;
  for (int i = 0; i < h.dim[0] && !found; ++i)
    for (int j = 0; j < h.dim[1] && !found; ++j)
      for (int k = 0; k < h.dim[2] && !found; ++k)
        if (!seen.count({i, j, k})) {
          first = {i, j, k};
          found = true;
        }
  throw InputError(source, lastLine, 0,
                   "DIM " + std::to_string(h.dim[0]) + " " + std::to_string(h.dim[1]) + " " +
                       std::to_string(h.dim[2]) + " (line " + std::to_string(h.dimLine) + ") needs " +
                       std::to_string(expected) + " rows, the file has " + std::to_string(snap.nodes.size()) +
                       " (truncated?); the first missing node is (" + std::to_string(first[0]) + "," +
                       std::to_string(first[1]) + "," + std::to_string(first[2]) + ")");
}

bool isIdentity(const std::array<double, 9>& o) {
  return o[0] == 1 && o[1] == 0 && o[2] == 0 && o[3] == 0 && o[4] == 1 && o[5] == 0 && o[6] == 0 && o[7] == 0 &&
         o[8] == 1;
}

// Orientations: a table of identity matrices carries none (nothing was measured).
void setOrientations(CoviseParse& p, Result& out) {
  if (std::all_of(p.matrices.begin(), p.matrices.end(), isIdentity)) {
    out.notes.push_back("every orientation matrix is the identity: no orientation was measured, "
                        "the snapshot has positions only");
    return;
  }
  for (std::size_t n = 0; n < p.snap.nodes.size(); ++n) {
    p.snap.nodes[n].measQuat = rotationOf(p.matrices[n].data(), p.source, p.snap.nodes[n].line, p.matrixColumns[n]);
    p.snap.nodes[n].trueQuat = Eigen::Quaterniond::Identity();
  }
}

// The unit: --units, else the file's "% units:", else OpenCOVER's mm; the two must agree.
void setUnit(CoviseParse& p, const Options& options, Result& out) {
  if (p.fileUnit && options.units && *p.fileUnit != *options.units)
    throw InputError(p.source, p.unitLine, 0,
                     std::string("the file declares units: ") + unitName(*p.fileUnit) + " but --units says " +
                         unitName(*options.units));
  if (options.units) {
    p.snap.unit = *options.units;
  } else if (p.fileUnit) {
    p.snap.unit = *p.fileUnit;
  } else {
    p.snap.unit = Unit::Millimetre;
    out.notes.push_back("units: mm (OpenCOVER's unit; calib.asc does not state its unit: --units declares another)");
  }
}

}  // namespace

Result importCovise(std::string_view text, const std::string& source, const Options& options) {
  CoviseParse p(source);
  p.snap.source = source;
  for (const TextLine& line : splitLines(text)) {
    p.lastLine = line.number;
    if (!line.text.empty() && line.text.front() == '%') {
      p.unitComment(line);
      continue;
    }
    if (isBlank(line.text)) continue;
    const auto t = splitBlanks(line.text);
    const std::string key = lowerCase(t.front().text);
    if (!p.h.complete()) p.headerLine(line, t, key);
    else p.row(line, t, key);
  }
  p.checkComplete();

  Result out;
  out.format = Format::Covise;
  setOrientations(p, out);
  setUnit(p, options, out);
  const Header& h = p.h;
  p.snap.metadata.emplace_back("imported_from", "covise " + baseName(source));
  p.snap.metadata.emplace_back(
      "covise_grid", "DIM " + std::to_string(h.dim[0]) + " " + std::to_string(h.dim[1]) + " " +
                         std::to_string(h.dim[2]) + " MIN " + formatDouble(h.min.x()) + " " +
                         formatDouble(h.min.y()) + " " + formatDouble(h.min.z()) + " MAX " +
                         formatDouble(h.max.x()) + " " + formatDouble(h.max.y()) + " " +
                         formatDouble(h.max.z()));
  out.snapshot = std::move(p.snap);
  checkImportedSnapshot(out.snapshot);
  return out;
}

}  // namespace fieldcal::import
