#include "fieldcal/io/snapshot.h"

#include <algorithm>
#include <cmath>

#include "io/csv_table.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/model/fit.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal {

using detail::CsvTable;

namespace {
constexpr std::size_t kMaxSnapshotBytes = std::size_t(512) << 20;

Eigen::Vector3d parseTransmitter(const detail::CsvComment& c, const std::string& source) {
  std::vector<detail::CsvField> f;
  long err = 0;
  detail::splitCsvLine(c.value, f, err);
  Eigen::Vector3d v;
  if (f.size() != 3)
    throw InputError(source, c.line, c.valueColumn, "transmitter needs three numbers: x,y,z");
  for (size_t k = 0; k < 3; ++k) {
    f[k].column += c.valueColumn - 1;
    v[long(k)] = detail::fieldNumber(f[k], c.line, source, "transmitter");
  }
  return v;
}

void checkDuplicates(const Snapshot& s) {
  if (auto dup = findCoincidentNodes(s, true))
    throw InputError(s.source, dup->later->line, 0,
                     "duplicate node: measured position equals that of line " + std::to_string(dup->earlier->line) +
                         " (the interpolation system would be singular)");
}
}  // namespace

std::optional<CoincidentNodes> findCoincidentNodes(const Snapshot& s, bool measured) {
  if (s.nodes.empty()) return std::nullopt;
  const std::vector<Eigen::Vector3d> pts = measured ? s.measuredPoints() : s.truePoints();
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double tol = 1e-9 * std::max(1.0, (hi - lo).norm());
  const auto dup = findCoincidentPoints(pts, tol);
  if (!dup) return std::nullopt;
  const SnapshotNode& a = s.nodes[dup->first];
  const SnapshotNode& b = s.nodes[dup->second];
  return a.line > b.line ? CoincidentNodes{&b, &a} : CoincidentNodes{&a, &b};
}

bool Snapshot::hasLattice() const {
  return !nodes.empty() &&
         std::all_of(nodes.begin(), nodes.end(), [](const SnapshotNode& n) { return bool(n.ijk); });
}

bool Snapshot::hasOrientation() const {
  return !nodes.empty() && std::all_of(nodes.begin(), nodes.end(), [](const SnapshotNode& n) {
    return n.measQuat && n.trueQuat;
  });
}

std::vector<Eigen::Vector3d> Snapshot::measuredPoints() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(nodes.size());
  for (const auto& n : nodes) out.push_back(n.measPos);
  return out;
}

std::vector<Eigen::Vector3d> Snapshot::truePoints() const {
  std::vector<Eigen::Vector3d> out;
  out.reserve(nodes.size());
  for (const auto& n : nodes) out.push_back(n.truePos);
  return out;
}

Snapshot parseSnapshot(std::string_view text, const std::string& source) {
  // The columns this reader uses (FORMATS.md); the text of any other is not kept.
  static const std::vector<std::string> kColumns = {
      "true_x", "true_y", "true_z", "meas_x", "meas_y", "meas_z", "i", "j", "k",
      "meas_qw", "meas_qx", "meas_qy", "meas_qz", "true_qw", "true_qx", "true_qy", "true_qz",
      "sd_x", "sd_y", "sd_z", "samples", "sensor", "track", "axis"};
  CsvTable t = detail::parseCsvTable(text, source, &kColumns);
  Snapshot s;
  s.source = source;
  s.unit = detail::unitsFromComments(t, source);
  for (const auto& c : t.comments) {
    if (c.key == "transmitter")
      s.transmitter = parseTransmitter(c, source);
    else if (!c.key.empty() && c.key != "units" && c.key != "unit")
      s.metadata.emplace_back(c.key, c.value);
  }
  // A tracks file has the snapshot's columns too, and would be read as a snapshot of its
  // samples: name the mistake instead (its track and axis columns, and no i,j,k).
  if (detail::findColumn(t.header, "track") >= 0 && detail::findColumn(t.header, "axis") >= 0 &&
      detail::findColumn(t.header, "i") < 0)
    throw InputError(source, t.headerLine, 0,
                     "this is a tracks file (columns track, axis, ...), not a snapshot: give it as the tracks");
  auto req = [&](const char* n) { return detail::requireColumn(t, n, source); };
  std::array<int, 3> tc{req("true_x"), req("true_y"), req("true_z")};
  std::array<int, 3> mc{req("meas_x"), req("meas_y"), req("meas_z")};
  std::array<int, 3> ijk{detail::findColumn(t.header, "i"), detail::findColumn(t.header, "j"),
                         detail::findColumn(t.header, "k")};
  int ijkFound = int(std::count_if(ijk.begin(), ijk.end(), [](int c) { return c >= 0; }));
  if (ijkFound != 0 && ijkFound != 3)
    throw InputError(source, t.headerLine, 0, "lattice indices need all of the columns i,j,k");
  auto mq = detail::quaternionColumns(t, "meas_q", source);
  auto tq = detail::quaternionColumns(t, "true_q", source);
  std::array<int, 3> sd{detail::findColumn(t.header, "sd_x"), detail::findColumn(t.header, "sd_y"),
                        detail::findColumn(t.header, "sd_z")};
  int sdFound = int(std::count_if(sd.begin(), sd.end(), [](int c) { return c >= 0; }));
  if (sdFound != 0 && sdFound != 3)
    throw InputError(source, t.headerLine, 0, "spread needs all of the columns sd_x,sd_y,sd_z");
  int samplesCol = detail::findColumn(t.header, "samples");
  int sensorCol = detail::findColumn(t.header, "sensor");

  s.nodes.reserve(t.rows.size());
  for (const auto& row : t.rows) {
    SnapshotNode n;
    n.line = row.line;
    n.truePos = detail::readPosition(row, tc, t, source, s.unit);
    n.measPos = detail::readPosition(row, mc, t, source, s.unit);
    if (ijkFound == 3) {
      std::array<int, 3> idx{};
      for (size_t k = 0; k < 3; ++k) {
        const auto& f = row.fields[size_t(ijk[k])];
        long v = 0;
        if (!parseInt(f.text, v) || v < -1000000 || v > 1000000)
          throw InputError(source, row.line, f.column,
                           "expected an integer lattice index in column '" +
                               t.header[size_t(ijk[k])] + "', got '" + f.text + "'");
        idx[k] = int(v);
      }
      n.ijk = idx;
    }
    if (mq) n.measQuat = detail::readQuaternion(row, *mq, t, source);
    if (tq) n.trueQuat = detail::readQuaternion(row, *tq, t, source);
    if (sdFound == 3) n.sd = detail::readVector(row, sd, t, source);
    if (samplesCol >= 0) {
      const auto& f = row.fields[size_t(samplesCol)];
      long v = 0;
      if (!parseInt(f.text, v) || v < 1 || v > 1000000000)
        throw InputError(source, row.line, f.column,
                         "expected a positive sample count, got '" + f.text + "'");
      n.samples = int(v);
    }
    if (sensorCol >= 0) n.sensor = row.fields[size_t(sensorCol)].text;
    s.nodes.push_back(std::move(n));
  }
  if (s.hasLattice()) {
    std::vector<std::pair<std::array<int, 3>, long>> seen;
    for (const auto& n : s.nodes) seen.emplace_back(*n.ijk, n.line);
    std::sort(seen.begin(), seen.end());
    for (size_t k = 1; k < seen.size(); ++k)
      if (seen[k].first == seen[k - 1].first)
        throw InputError(source, std::max(seen[k].second, seen[k - 1].second), 0,
                         "duplicate lattice index (" + std::to_string(seen[k].first[0]) + "," +
                             std::to_string(seen[k].first[1]) + "," +
                             std::to_string(seen[k].first[2]) + ") also on line " +
                             std::to_string(std::min(seen[k].second, seen[k - 1].second)));
  }
  checkDuplicates(s);
  return s;
}

Snapshot readSnapshotFile(const std::string& path) {
  std::string bytes = readFileBytes(path, kMaxSnapshotBytes);
  Snapshot s = parseSnapshot(bytes, path);
  s.sha256 = sha256Hex(bytes);
  return s;
}

std::string formatSnapshot(const Snapshot& s) {
  std::string out;
  out += "# units: ";
  out += unitName(s.unit);
  out += '\n';
  if (s.transmitter) {
    out += "# transmitter: ";
    for (long k = 0; k < 3; ++k) {
      if (k) out += ',';
      appendDouble(out, (*s.transmitter)[k]);
    }
    out += '\n';
  }
  for (const auto& [k, v] : s.metadata) out += "# " + k + ": " + v + "\n";
  bool lattice = s.hasLattice();
  bool mq = !s.nodes.empty() && std::all_of(s.nodes.begin(), s.nodes.end(),
                                            [](const SnapshotNode& n) { return bool(n.measQuat); });
  bool tq = !s.nodes.empty() && std::all_of(s.nodes.begin(), s.nodes.end(),
                                            [](const SnapshotNode& n) { return bool(n.trueQuat); });
  bool sd = !s.nodes.empty() &&
            std::all_of(s.nodes.begin(), s.nodes.end(), [](const SnapshotNode& n) { return bool(n.sd); });
  bool samples = !s.nodes.empty() && std::all_of(s.nodes.begin(), s.nodes.end(),
                                                 [](const SnapshotNode& n) { return bool(n.samples); });
  bool sensor = std::any_of(s.nodes.begin(), s.nodes.end(),
                            [](const SnapshotNode& n) { return !n.sensor.empty(); });
  std::string header;
  if (lattice) header += "i,j,k,";
  header += "true_x,true_y,true_z,meas_x,meas_y,meas_z";
  if (mq) header += ",meas_qw,meas_qx,meas_qy,meas_qz";
  if (tq) header += ",true_qw,true_qx,true_qy,true_qz";
  if (sd) header += ",sd_x,sd_y,sd_z";
  if (samples) header += ",samples";
  if (sensor) header += ",sensor";
  out += header + "\n";
  auto vec = [&](const Eigen::Vector3d& v) {
    for (long k = 0; k < 3; ++k) {
      out += ',';
      appendDouble(out, v[k]);
    }
  };
  auto quat = [&](const Eigen::Quaterniond& q) {
    for (double c : {q.w(), q.x(), q.y(), q.z()}) {
      out += ',';
      appendDouble(out, c);
    }
  };
  for (const auto& n : s.nodes) {
    if (lattice)
      out += std::to_string((*n.ijk)[0]) + "," + std::to_string((*n.ijk)[1]) + "," +
             std::to_string((*n.ijk)[2]) + ",";
    appendDouble(out, n.truePos.x());
    out += ',';
    appendDouble(out, n.truePos.y());
    out += ',';
    appendDouble(out, n.truePos.z());
    vec(n.measPos);
    if (mq) quat(*n.measQuat);
    if (tq) quat(*n.trueQuat);
    if (sd) vec(*n.sd);
    if (samples) out += "," + std::to_string(*n.samples);
    if (sensor) {
      out += ',';
      detail::appendCsvField(out, n.sensor);
    }
    out += '\n';
  }
  return out;
}

void writeSnapshotFile(const Snapshot& snapshot, const std::string& path) {
  writeFileAtomically(path, formatSnapshot(snapshot));
}


void convertUnits(Snapshot& s, Unit unit) {
  double f = unitFactor(s.unit, unit);
  s.unit = unit;
  if (f == 1.0) return;
  for (auto& n : s.nodes) {
    n.truePos *= f;
    n.measPos *= f;
    if (n.sd) *n.sd *= f;
  }
  if (s.transmitter) *s.transmitter *= f;
}
}  // namespace fieldcal
