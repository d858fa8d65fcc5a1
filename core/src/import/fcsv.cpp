// 3D Slicer markups fiducial lists (.fcsv, vtkMRMLMarkupsFiducialStorageNode): one file
// of true points, one of readings, matched by label.
//
//   # Markups fiducial file version = 4.13
//   # CoordinateSystem = LPS            (or RAS; older files: 0 = RAS, 1 = LPS)
//   # columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID
//   0,-19.9,13.9,29.4,0,0,0,1,1,1,0,F-1,,
//
// Positions are in the file's coordinate system, millimetres. ow,ox,oy,oz is the point's
// orientation as angle (degrees) and axis (Slicer's description: "angle and axis, default
// 0,0,0,1"), which Slicer writes in RAS whatever the file's system. vis, sel, lock, desc,
// associatedNodeID and id are ignored.
#include <cmath>
#include <map>

#include "fieldcal/base/errors.h"
#include "fieldcal/import/import.h"
#include "fieldcal/import/text_util.h"
#include "fieldcal/io/csv_reader.h"

namespace fieldcal::import {

namespace {
enum class Space { Ras, Lps };

struct Point {
  std::string label;
  Eigen::Vector3d pos;
  Eigen::Quaterniond orientation;  // in RAS
  bool rotated = false;            // not the identity
  long line = 0;
};

struct FcsvFile {
  std::string source;
  std::string version;
  Space space = Space::Ras;
  bool spaceStated = false;
  std::vector<Point> points;
};

const char* spaceName(Space s) { return s == Space::Lps ? "LPS" : "RAS"; }

int columnOf(const std::vector<std::string>& cols, const char* name) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i] == name) return int(i);
  return -1;
}

// A '#' line: the format's version, its coordinate system, its columns; else a comment.
void readHeaderComment(std::string_view t, long lineNumber, const std::string& source, FcsvFile& f,
                       std::vector<std::string>& cols, bool& haveVersion) {
  const std::string_view body = trimBlanks(t.substr(1));
  const auto eq = body.find('=');
  if (eq == std::string_view::npos) return;  // a plain comment
  const std::string key = lowerCase(trimBlanks(body.substr(0, eq)));
  const std::string_view value = trimBlanks(body.substr(eq + 1));
  if (key == "markups fiducial file version") {
    f.version = std::string(value);
    haveVersion = true;
  } else if (key == "coordinatesystem") {
    const std::string v = lowerCase(value);
    if (v == "lps" || v == "1") {
      f.space = Space::Lps;
    } else if (v == "ras" || v == "0") {
      f.space = Space::Ras;
    } else {
      throw InputError(source, lineNumber, 0,
                       "unknown CoordinateSystem '" + std::string(value) + "' (LPS, RAS, 0 = RAS, 1 = LPS)");
    }
    f.spaceStated = true;
  } else if (key == "columns") {
    cols.clear();
    std::size_t pos = 0;
    while (pos <= value.size()) {
      std::size_t end = value.find(',', pos);
      if (end == std::string_view::npos) end = value.size();
      cols.push_back(lowerCase(trimBlanks(value.substr(pos, end - pos))));
      pos = end + 1;
    }
  }
}

// The point's orientation from its ow, ox, oy, oz columns (an angle in degrees about an
// axis; an empty field keeps Slicer's default, angle 0 about z).
template <class Field, class ColumnOf>
void readOrientation(Point& p, const int (&oc)[4], const std::vector<std::string>& cols, Field&& field,
                     ColumnOf&& columnOfField, const std::string& source) {
  double o[4] = {0, 0, 0, 1};
  for (int e = 0; e < 4; ++e) {
    const std::string v = field(oc[e]);
    if (!v.empty())
      o[e] = numberAt(v, source, p.line, columnOfField(oc[e]), "orientation column " + cols[std::size_t(oc[e])]);
  }
  const Eigen::Vector3d axis(o[1], o[2], o[3]);
  if (o[0] == 0.0) return;
  if (!(axis.norm() > 0))
    throw InputError(source, p.line, columnOfField(oc[1]),
                     "orientation: angle " + std::string(field(oc[0])) + " about a zero axis");
  const double half = 0.5 * o[0] * M_PI / 180.0;
  const Eigen::Vector3d u = axis.normalized();
  p.orientation =
      Eigen::Quaterniond(std::cos(half), std::sin(half) * u.x(), std::sin(half) * u.y(), std::sin(half) * u.z());
  p.rotated = true;
}

FcsvFile parseFcsv(std::string_view text, const std::string& source) {
  FcsvFile f;
  f.source = source;
  std::vector<std::string> cols = {"id", "x",   "y",   "z",    "ow",    "ox",   "oy",
                                   "oz", "vis", "sel", "lock", "label", "desc", "associatednodeid"};
  bool haveVersion = false;
  std::vector<CsvSpan> spans;
  std::string scratch;
  std::map<std::string, long> labels;
  for (const TextLine& line : splitLines(text)) {
    const std::string_view t = trimBlanks(line.text);
    if (t.empty()) continue;
    if (t.front() == '#') {
      readHeaderComment(t, line.number, source, f, cols, haveVersion);
      continue;
    }
    if (!haveVersion)
      throw InputError(source, line.number, 0,
                       "a point before the '# Markups fiducial file version = ' line: not a Slicer 4 or "
                       "later markups file (Slicer 3 fiducial lists are not read)");
    const int cx = columnOf(cols, "x"), cy = columnOf(cols, "y"), cz = columnOf(cols, "z");
    const int cl = columnOf(cols, "label");
    if (cx < 0 || cy < 0 || cz < 0 || cl < 0)
      throw InputError(source, line.number, 0, "the '# columns =' line names no x, y, z or label column");
    const int cw = columnOf(cols, "ow"), cox = columnOf(cols, "ox"), coy = columnOf(cols, "oy"),
              coz = columnOf(cols, "oz");
    long errColumn = 0;
    if (!splitCsvSpans(line.text, spans, errColumn))
      throw InputError(source, line.number, errColumn, "unterminated quoted field");
    if (spans.size() != cols.size())
      throw InputError(source, line.number, 0,
                       "expected " + std::to_string(cols.size()) + " fields (" + std::to_string(cols.size()) +
                           " columns), got " + std::to_string(spans.size()) + " (truncated line?)");
    auto field = [&](int c) { return std::string(csvFieldValue(line.text, spans[std::size_t(c)], scratch)); };
    Point p;
    p.line = line.number;
    const int xyz[3] = {cx, cy, cz};
    for (int a = 0; a < 3; ++a)
      p.pos[a] = numberAt(field(xyz[a]), source, line.number, spans[std::size_t(xyz[a])].column,
                          std::string("column ") + "xyz"[a]);
    p.label = field(cl);
    if (p.label.empty())
      throw InputError(source, line.number, spans[std::size_t(cl)].column,
                       "empty label: points are matched by label");
    if (auto [it, fresh] = labels.emplace(p.label, line.number); !fresh)
      throw InputError(source, line.number, spans[std::size_t(cl)].column,
                       "duplicate label '" + p.label + "' (also on line " + std::to_string(it->second) +
                           "): points are matched by label");
    p.orientation = Eigen::Quaterniond::Identity();
    if (cw >= 0 && cox >= 0 && coy >= 0 && coz >= 0) {
      const int oc[4] = {cw, cox, coy, coz};
      readOrientation(p, oc, cols, field, [&](int c) { return spans[std::size_t(c)].column; }, source);
    }
    f.points.push_back(std::move(p));
  }
  if (!haveVersion)
    throw InputError(source, 0, 0, "no '# Markups fiducial file version = ' line: not a Slicer markups file");
  if (f.points.empty()) throw InputError(source, 0, 0, "no points");
  return f;
}

// RAS <-> LPS: x and y change sign (a half turn about z), for points and orientations.
Eigen::Vector3d flipXY(const Eigen::Vector3d& p) { return {-p.x(), -p.y(), p.z()}; }
Eigen::Quaterniond flipXY(const Eigen::Quaterniond& q) {
  return Eigen::Quaterniond(q.w(), -q.x(), -q.y(), q.z());  // Rz(pi) q Rz(pi)^-1
}
}  // namespace

Result importFcsv(std::string_view trueText, const std::string& trueSource, std::string_view readingsText,
                  const std::string& readingsSource, const Options& options) {
  const FcsvFile truth = parseFcsv(trueText, trueSource);
  const FcsvFile readings = parseFcsv(readingsText, readingsSource);
  Result out;
  out.format = Format::Fcsv;
  for (const FcsvFile* f : {&truth, &readings})
    if (!f->spaceStated)
      out.notes.push_back(baseName(f->source) + " states no CoordinateSystem: RAS assumed (Slicer's reader does the same)");
  const Space space = truth.space;  // the snapshot's frame: the true points' system
  if (readings.space != truth.space)
    out.notes.push_back(std::string("readings converted from ") + spaceName(readings.space) + " to " +
                        spaceName(space) + " (x and y change sign), the true points' coordinate system");

  std::map<std::string, const Point*> byLabel;
  for (const Point& p : readings.points) byLabel.emplace(p.label, &p);
  std::map<std::string, long> trueLabels;
  for (const Point& p : truth.points) trueLabels.emplace(p.label, p.line);
  for (const Point& p : readings.points)
    if (!trueLabels.count(p.label))
      throw InputError(readingsSource, p.line, 0,
                       "label '" + p.label + "' has no true point in " + baseName(trueSource) + " (matched by label)");
  bool rotated = false;
  for (const Point& p : truth.points) {
    const auto it = byLabel.find(p.label);
    if (it == byLabel.end())
      throw InputError(trueSource, p.line, 0,
                       "label '" + p.label + "' has no reading in " + baseName(readingsSource) + " (matched by label)");
    rotated = rotated || p.rotated || it->second->rotated;
  }

  Snapshot& s = out.snapshot;
  s.source = trueSource;
  for (const Point& p : truth.points) {
    const Point& r = *byLabel.at(p.label);
    SnapshotNode n;
    n.line = p.line;
    n.truePos = p.pos;
    n.measPos = readings.space == space ? r.pos : flipXY(r.pos);
    if (rotated) {
      // Orientations are RAS in both files: into the snapshot's frame.
      n.trueQuat = space == Space::Lps ? flipXY(p.orientation) : p.orientation;
      n.measQuat = space == Space::Lps ? flipXY(r.orientation) : r.orientation;
    }
    s.nodes.push_back(std::move(n));
  }
  if (!rotated) out.notes.push_back("every point's orientation is the identity: the snapshot has positions only");
  if (options.units) {
    s.unit = *options.units;
  } else {
    s.unit = Unit::Millimetre;
  }
  s.metadata.emplace_back("imported_from", "fcsv " + baseName(trueSource) + " (true points, Slicer " +
                                               truth.version + ")");
  s.metadata.emplace_back("imported_readings_from", "fcsv " + baseName(readingsSource) + " (readings, Slicer " +
                                                        readings.version + ")");
  s.metadata.emplace_back("coordinate_system", spaceName(space));
  checkImportedSnapshot(s);
  return out;
}

}  // namespace fieldcal::import
