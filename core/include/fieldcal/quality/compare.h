// Repeatability (paper §4.4): distances between corresponding nodes of two snapshots.
#pragma once

#include <string>
#include <vector>

#include "fieldcal/io/snapshot.h"

namespace fieldcal {

struct Histogram {
  double binWidth = 0.0;
  std::vector<double> edges;         // size = counts.size() + 1, starting at 0
  std::vector<std::size_t> counts;
};

struct DistanceStats {
  std::size_t count = 0;
  double mean = 0.0;
  double median = 0.0;
  double p95 = 0.0;
  double max = 0.0;
  double rms = 0.0;
};

// Summary of a set of non-negative distances; percentiles by linear interpolation.
DistanceStats summarizeDistances(std::vector<double> distances);
// Histogram with `bins` equal bins from 0 to the maximum (rounded up to a readable width).
Histogram makeHistogram(const std::vector<double>& values, int bins = 20);

struct SnapshotComparison {
  std::string matchedBy;  // "ijk" or "true position"
  struct Pair {
    std::size_t a, b;  // node indices
    double distance;   // |meas_a - meas_b|, in A's units
  };
  std::vector<Pair> pairs;
  std::size_t unmatchedA = 0, unmatchedB = 0;
  DistanceStats stats;
  Histogram histogram;
  Unit unit = Unit::Centimetre;
};

// Matches nodes by i,j,k when both snapshots have them, else by true position (nearest
// true point within 1 % of A's mean node spacing, one-to-one). B is converted to A's
// units. Throws InputError when nothing matches, and when two nodes of the same i,j,k have
// true points more than a tenth of A's node spacing apart (the snapshots then do not share
// a lattice), naming B's line.
SnapshotComparison compareSnapshots(const Snapshot& a, const Snapshot& b);

}  // namespace fieldcal
