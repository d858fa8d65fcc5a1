#include "fieldcal/quality/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/model/local_fit.h"

namespace fieldcal {

DistanceStats summarizeDistances(std::vector<double> d) {
  DistanceStats s;
  s.count = d.size();
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  double sum = 0, sumSq = 0;
  for (double v : d) {
    sum += v;
    sumSq += v * v;
  }
  s.mean = sum / double(d.size());
  s.rms = std::sqrt(sumSq / double(d.size()));
  s.max = d.back();
  auto pct = [&](double p) {
    double pos = p * double(d.size() - 1);
    std::size_t lo = std::size_t(std::floor(pos));
    std::size_t hi = std::min(lo + 1, d.size() - 1);
    double t = pos - double(lo);
    return d[lo] * (1 - t) + d[hi] * t;
  };
  s.median = pct(0.5);
  s.p95 = pct(0.95);
  return s;
}

Histogram makeHistogram(const std::vector<double>& values, int bins) {
  Histogram h;
  bins = std::max(bins, 1);
  double maxV = 0;
  for (double v : values) maxV = std::max(maxV, v);
  if (maxV <= 0) maxV = 1;
  // Round the bin width up to 1, 2 or 5 times a power of ten, so edges read well.
  double raw = maxV / bins;
  double p10 = std::pow(10.0, std::floor(std::log10(raw)));
  double width = p10;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * p10 >= raw) {
      width = m * p10;
      break;
    }
  int count = int(std::ceil(maxV / width));
  if (count * width <= maxV) ++count;
  h.binWidth = width;
  h.counts.assign(std::size_t(count), 0);
  for (int k = 0; k <= count; ++k) h.edges.push_back(k * width);
  for (double v : values) {
    std::size_t b = std::size_t(std::min(double(count - 1), std::floor(v / width)));
    ++h.counts[b];
  }
  return h;
}

SnapshotComparison compareSnapshots(const Snapshot& a, const Snapshot& bIn) {
  Snapshot b = bIn;
  convertUnits(b, a.unit);
  SnapshotComparison cmp;
  cmp.unit = a.unit;
  std::vector<bool> usedB(b.nodes.size(), false);
  if (a.hasLattice() && b.hasLattice()) {
    cmp.matchedBy = "ijk";
    std::map<std::array<int, 3>, std::size_t> index;
    for (std::size_t j = 0; j < b.nodes.size(); ++j) index[*b.nodes[j].ijk] = j;
    // The same index must name the same true point: else the two snapshots do not share a
    // lattice, and the distances between their readings would compare different places.
    const double h = meanNearestNeighbourDistance(a.truePoints());
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      auto it = index.find(*a.nodes[i].ijk);
      if (it == index.end()) continue;
      const SnapshotNode& na = a.nodes[i];
      const SnapshotNode& nb = b.nodes[it->second];
      const double apart = (na.truePos - nb.truePos).norm();
      if (!(apart <= 0.1 * h)) {
        const auto& ijk = *na.ijk;
        throw InputError(b.source, nb.line, 0,
                         "node (" + std::to_string(ijk[0]) + "," + std::to_string(ijk[1]) + "," +
                             std::to_string(ijk[2]) + ") has its true point " + formatDouble(apart) + " " +
                             unitName(a.unit) + " from that of the same index in " + a.source + " (line " +
                             std::to_string(na.line) + "; more than a tenth of the node spacing " +
                             formatDouble(h) + "): the snapshots do not share a lattice");
      }
      usedB[it->second] = true;
      cmp.pairs.push_back({i, it->second, (a.nodes[i].measPos - b.nodes[it->second].measPos).norm()});
    }
  } else {
    cmp.matchedBy = "true position";
    // Tolerance: 1 % of A's mean nearest-neighbour spacing of the true points.
    double sumNN = 0;
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < a.nodes.size(); ++j)
        if (i != j) best = std::min(best, (a.nodes[i].truePos - a.nodes[j].truePos).norm());
      sumNN += std::isfinite(best) ? best : 0.0;
    }
    double tol = 0.01 * sumNN / double(std::max<std::size_t>(1, a.nodes.size()));
    for (std::size_t i = 0; i < a.nodes.size(); ++i) {
      std::size_t bestJ = b.nodes.size();
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < b.nodes.size(); ++j) {
        if (usedB[j]) continue;
        double d = (a.nodes[i].truePos - b.nodes[j].truePos).norm();
        if (d < best) {
          best = d;
          bestJ = j;
        }
      }
      if (bestJ == b.nodes.size() || best > tol) continue;
      usedB[bestJ] = true;
      cmp.pairs.push_back({i, bestJ, (a.nodes[i].measPos - b.nodes[bestJ].measPos).norm()});
    }
  }
  cmp.unmatchedA = a.nodes.size() - cmp.pairs.size();
  cmp.unmatchedB = std::size_t(std::count(usedB.begin(), usedB.end(), false));
  if (cmp.pairs.empty())
    throw InputError(b.source, 0, 0,
                     "no node matches a node of " + a.source + " (matched by " + cmp.matchedBy + ")");
  std::vector<double> d;
  for (const auto& p : cmp.pairs) d.push_back(p.distance);
  cmp.stats = summarizeDistances(d);
  cmp.histogram = makeHistogram(d);
  return cmp;
}

}  // namespace fieldcal
