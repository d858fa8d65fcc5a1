// A snapshot of the tracker's field: at each node, the true position Q_i and the
// position P_i the tracker reported there (paper §3.2), plus optional extras.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/base/units.h"

namespace fieldcal {

struct SnapshotNode {
  Eigen::Vector3d truePos = Eigen::Vector3d::Zero();
  Eigen::Vector3d measPos = Eigen::Vector3d::Zero();
  std::optional<std::array<int, 3>> ijk;       // lattice indices
  std::optional<Eigen::Quaterniond> measQuat;  // Hamilton, sensor frame -> tracker frame
  std::optional<Eigen::Quaterniond> trueQuat;
  std::optional<Eigen::Vector3d> sd;  // spread of the averaged samples
  std::optional<int> samples;         // number of samples averaged
  std::string sensor;
  long line = 0;  // line in the source file, for messages
};

struct Snapshot {
  std::string source;  // file name (for messages and provenance)
  std::string sha256;  // of the file's bytes, hex; empty when not read from a file
  Unit unit = Unit::Centimetre;
  std::vector<SnapshotNode> nodes;
  // Transmitter position in tracker space, from a "# transmitter: x,y,z" comment.
  std::optional<Eigen::Vector3d> transmitter;
  // "# key: value" comments other than units/transmitter, in file order.
  std::vector<std::pair<std::string, std::string>> metadata;

  bool hasLattice() const;      // every node has i,j,k
  bool hasOrientation() const;  // every node has meas and true quaternions
  std::vector<Eigen::Vector3d> measuredPoints() const;
  std::vector<Eigen::Vector3d> truePoints() const;
};

// Reads a snapshot CSV (see docs/FORMATS.md). Throws InputError naming file, line, column.
Snapshot readSnapshotFile(const std::string& path);
// Parses snapshot CSV text; `source` names it in messages.
Snapshot parseSnapshot(std::string_view text, const std::string& source);
// Writes a snapshot CSV (atomic replace). Numbers are written so they round-trip exactly.
void writeSnapshotFile(const Snapshot& snapshot, const std::string& path);
std::string formatSnapshot(const Snapshot& snapshot);
// Two nodes of one snapshot whose positions coincide: `later` is the one on the later line.
struct CoincidentNodes {
  const SnapshotNode* earlier;
  const SnapshotNode* later;
};
// The first pair of nodes whose measured (or, with measured = false, true) positions agree
// to 1e-9 of the diagonal of their box (at least 1e-9 units), or nothing. The readers of
// snapshots and of peers' tables refuse such a pair, each in its own words.
std::optional<CoincidentNodes> findCoincidentNodes(const Snapshot& snapshot, bool measured);
// Rescales all lengths (positions, spreads, transmitter) to `unit`.
void convertUnits(Snapshot& snapshot, Unit unit);

}  // namespace fieldcal
