// Straight-line evaluation tracks (paper §4.1): the sensor moves along lines on which
// two of the three true coordinates are known constants.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/base/units.h"

namespace fieldcal {

struct TrackSample {
  Eigen::Vector3d meas = Eigen::Vector3d::Zero();
  // True position; the coordinate along the track's axis may be NaN (unknown).
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();
  std::optional<Eigen::Quaterniond> measQuat;
  std::optional<Eigen::Quaterniond> trueQuat;
  long line = 0;
};

struct Track {
  std::string name;
  int axis = 0;  // 0, 1, 2 for x, y, z: the coordinate that varies along the line
  std::vector<TrackSample> samples;
};

struct TrackSet {
  std::string source;
  Unit unit = Unit::Centimetre;
  std::vector<Track> tracks;  // in order of first appearance in the file
  std::size_t sampleCount() const;
};

// Whether a header's names (csvHeaderNames) are a tracks file's: the `track` and `axis`
// columns. The app asks it to open a dropped or recent file as tracks, or to refuse a
// tracks file opened as a snapshot.
bool isTracksHeader(const std::vector<std::string>& names);

TrackSet readTracksFile(const std::string& path);
TrackSet parseTracks(std::string_view text, const std::string& source);
void writeTracksFile(const TrackSet& tracks, const std::string& path);  // atomic replace
std::string formatTracks(const TrackSet& tracks);
// Rescales all lengths to `unit` (no-op when already in it).
void convertUnits(TrackSet& tracks, Unit unit);

}  // namespace fieldcal
