// Measuring a simulated site as the paper did (§3.2, §4.1): a lattice of nodes, each the
// average of many tracker readings at a sensor placed with limited accuracy, and
// straight-line tracks read one sample at a time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fieldcal/sim/cave.h"
#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"

namespace fieldcal::sim {

struct SiteOptions {
  Profile profile = Profile::Ac;
  std::uint64_t seed = 1;
  std::array<int, 3> lattice{{6, 6, 4}};  // nodes along x, y, z
  double latticeMin = 20.0;               // cm: nodes span [min, max] on every axis
  double latticeMax = 220.0;
  int samples = 50;          // readings averaged per node
  double placementSd = 0.5;  // cm, per axis: where the sensor really was vs the nominal node
  double noise = 5e-5;       // per-sample field noise sd, as a fraction of the field at 1 m
  int tracksPerAxis = 3;     // straight lines along each of x, y, z
  int trackPoints = 30;      // single readings per line
  bool metal = true;         // false: the same transmitter in an empty room
  std::uint64_t arrangement = 0;  // > 0: the metal moved and resized (rearrangeRoom)
};

// One lattice node, lengths in cm, rotations sensor -> room.
struct SiteNode {
  std::array<int, 3> ijk{{0, 0, 0}};
  Eigen::Vector3d nominal = Eigen::Vector3d::Zero();   // recorded true position
  Eigen::Vector3d actual = Eigen::Vector3d::Zero();    // where the sensor really was
  Eigen::Vector3d measured = Eigen::Vector3d::Zero();  // mean of the reported positions
  Eigen::Vector3d sd = Eigen::Vector3d::Zero();        // sample sd of the reported positions
  Eigen::Quaterniond trueQuat = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond measQuat = Eigen::Quaterniond::Identity();
  int samples = 0;
};

struct SiteTrackSample {
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();
  Eigen::Vector3d measured = Eigen::Vector3d::Zero();
  Eigen::Quaterniond trueQuat = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond measQuat = Eigen::Quaterniond::Identity();
};

struct SiteTrack {
  std::string name;
  int axis = 0;
  std::vector<SiteTrackSample> samples;
};

struct Site {
  SiteOptions options;
  Room room;
  std::vector<SiteNode> nodes;
  std::vector<SiteTrack> tracks;
};

// Simulates the measurement campaign. Deterministic for given options (mt19937_64 and
// Box-Muller; no std::normal_distribution). Throws std::invalid_argument on bad options.
Site simulateSite(const SiteOptions& options);

// Reported positions are written rounded to 1e-4 cm and quaternions to 1e-9 (finer than
// any tracker reports), which keeps files short and byte-stable.
Snapshot toSnapshot(const Site& site);
TrackSet toTrackSet(const Site& site);
// The README written next to the files: the room, the transmitter, the parameters and
// the error statistics.
std::string siteReadme(const Site& site, const std::string& command);

// Error statistics of a site's lattice (|measured - nominal|, cm).
struct ErrorStats {
  double max = 0.0;
  double mean = 0.0;
  double median = 0.0;
  std::size_t count = 0;
};
ErrorStats latticeErrorStats(const Site& site);
// The same restricted to nodes within `radiusCm` of `centreCm` (or outside it).
ErrorStats latticeErrorStatsNear(const Site& site, const Eigen::Vector3d& centreCm, double radiusCm,
                                 bool inside);
// Centre of the projector's dipoles (the strongest local scatterer) in room cm, and the
// radius within which nodes count as "near the projector" in the statistics (about the
// ten back-layer nodes facing it).
Eigen::Vector3d projectorPositionCm(const Room& room);
constexpr double kNearProjectorCm = 170.0;

}  // namespace fieldcal::sim
