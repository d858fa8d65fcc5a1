#include "fieldcal/io/tracks.h"

#include <algorithm>

#include <cmath>
#include <limits>
#include <map>

#include "io/csv_table.h"
#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"

namespace fieldcal {

bool isTracksHeader(const std::vector<std::string>& names) {
  return std::find(names.begin(), names.end(), "track") != names.end() &&
         std::find(names.begin(), names.end(), "axis") != names.end();
}

namespace {
constexpr std::size_t kMaxTracksBytes = std::size_t(512) << 20;

int parseAxis(std::string_view s) {
  if (s == "x" || s == "X") return 0;
  if (s == "y" || s == "Y") return 1;
  if (s == "z" || s == "Z") return 2;
  return -1;
}
}  // namespace

std::size_t TrackSet::sampleCount() const {
  std::size_t n = 0;
  for (const auto& t : tracks) n += t.samples.size();
  return n;
}

TrackSet parseTracks(std::string_view text, const std::string& source) {
  // The columns this reader uses (FORMATS.md); the text of any other is not kept.
  static const std::vector<std::string> kColumns = {
      "track", "axis", "meas_x", "meas_y", "meas_z", "true_x", "true_y", "true_z",
      "meas_qw", "meas_qx", "meas_qy", "meas_qz", "true_qw", "true_qx", "true_qy", "true_qz"};
  detail::CsvTable t = detail::parseCsvTable(text, source, &kColumns);
  TrackSet set;
  set.source = source;
  set.unit = detail::unitsFromComments(t, source);
  auto req = [&](const char* n) { return detail::requireColumn(t, n, source); };
  int trackCol = req("track");
  int axisCol = req("axis");
  std::array<int, 3> mc{req("meas_x"), req("meas_y"), req("meas_z")};
  std::array<int, 3> tc{req("true_x"), req("true_y"), req("true_z")};
  auto mq = detail::quaternionColumns(t, "meas_q", source);
  auto tq = detail::quaternionColumns(t, "true_q", source);
  std::map<std::string, std::size_t> index;
  for (const auto& row : t.rows) {
    const auto& nameField = row.fields[size_t(trackCol)];
    if (nameField.text.empty())
      throw InputError(source, row.line, nameField.column, "empty track name");
    const auto& axisField = row.fields[size_t(axisCol)];
    int axis = parseAxis(axisField.text);
    if (axis < 0)
      throw InputError(source, row.line, axisField.column,
                       "axis must be x, y or z, got '" + axisField.text + "'");
    TrackSample s;
    s.line = row.line;
    s.meas = detail::readPosition(row, mc, t, source, set.unit);
    for (size_t k = 0; k < 3; ++k) {
      const auto& f = row.fields[size_t(tc[k])];
      if (int(k) == axis && f.text.empty())
        s.truth[long(k)] = std::numeric_limits<double>::quiet_NaN();
      else {
        s.truth[long(k)] = detail::fieldNumber(f, row.line, source, t.header[size_t(tc[k])]);
        detail::checkCoordinate(s.truth[long(k)], f, row.line, source, t.header[size_t(tc[k])], set.unit);
      }
    }
    if (mq) s.measQuat = detail::readQuaternion(row, *mq, t, source);
    if (tq) s.trueQuat = detail::readQuaternion(row, *tq, t, source);
    auto [it, inserted] = index.emplace(nameField.text, set.tracks.size());
    if (inserted) {
      Track tr;
      tr.name = nameField.text;
      tr.axis = axis;
      set.tracks.push_back(std::move(tr));
    }
    Track& tr = set.tracks[it->second];
    if (tr.axis != axis)
      throw InputError(source, row.line, axisField.column,
                       "track '" + tr.name + "' changes axis (first given on line " +
                           std::to_string(tr.samples.front().line) + ")");
    tr.samples.push_back(std::move(s));
  }
  return set;
}

TrackSet readTracksFile(const std::string& path) {
  return parseTracks(readFileBytes(path, kMaxTracksBytes), path);
}

std::string formatTracks(const TrackSet& set) {
  bool mq = false, tq = false;
  for (const auto& tr : set.tracks)
    for (const auto& s : tr.samples) {
      mq = mq || s.measQuat.has_value();
      tq = tq || s.trueQuat.has_value();
    }
  std::string out = "# units: ";
  out += unitName(set.unit);
  out += "\ntrack,axis,meas_x,meas_y,meas_z,true_x,true_y,true_z";
  if (mq) out += ",meas_qw,meas_qx,meas_qy,meas_qz";
  if (tq) out += ",true_qw,true_qx,true_qy,true_qz";
  out += '\n';
  static const char* axes = "xyz";
  auto quat = [&](const std::optional<Eigen::Quaterniond>& q) {
    Eigen::Quaterniond v = q ? *q : Eigen::Quaterniond::Identity();
    for (double c : {v.w(), v.x(), v.y(), v.z()}) {
      out += ',';
      appendDouble(out, c);
    }
  };
  for (const auto& tr : set.tracks)
    for (const auto& s : tr.samples) {
      detail::appendCsvField(out, tr.name);
      out += ',';
      out += axes[tr.axis];
      for (long k = 0; k < 3; ++k) {
        out += ',';
        appendDouble(out, s.meas[k]);
      }
      for (long k = 0; k < 3; ++k) {
        out += ',';
        if (!std::isnan(s.truth[k])) appendDouble(out, s.truth[k]);
      }
      if (mq) quat(s.measQuat);
      if (tq) quat(s.trueQuat);
      out += '\n';
    }
  return out;
}

void writeTracksFile(const TrackSet& tracks, const std::string& path) {
  writeFileAtomically(path, formatTracks(tracks));
}


void convertUnits(TrackSet& set, Unit unit) {
  double f = unitFactor(set.unit, unit);
  set.unit = unit;
  if (f == 1.0) return;
  for (auto& tr : set.tracks)
    for (auto& s : tr.samples) {
      s.meas *= f;
      s.truth *= f;
    }
}
}  // namespace fieldcal
