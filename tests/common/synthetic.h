// Synthetic ground truth for the tests: a lattice with a known smooth analytic warp.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <random>
#include <vector>

#include "fieldcal/io/snapshot.h"
#include "fieldcal/io/tracks.h"

namespace fieldcal::testing {

// A smooth, invertible-looking warp of the order of the paper's distortions (tens of cm
// over a 240 cm cave). Tests only need it to be a known function.
inline Eigen::Vector3d analyticWarp(const Eigen::Vector3d& p) {
  return {p.x() + 0.08 * (p.y() - 120) + 10 * std::sin(p.z() / 80),
          p.y() + 0.05 * p.x() + 8 * std::cos(p.x() / 70),
          p.z() + 0.0004 * (p.x() - 120) * (p.x() - 120)};
}

// nx*ny*nz lattice over a 240 cm cube; true = lattice point, measured = warp(true)
// (+ optional Gaussian noise of sd `noise`).
inline Snapshot latticeSnapshot(int nx = 6, int ny = 6, int nz = 4, double noise = 0.0,
                                unsigned seed = 1) {
  Snapshot s;
  s.source = "synthetic";
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  long line = 2;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        SnapshotNode node;
        node.ijk = std::array<int, 3>{i, j, k};
        node.truePos = {240.0 * i / (nx - 1), 240.0 * j / (ny - 1), 30 + 180.0 * k / std::max(1, nz - 1)};
        node.measPos = analyticWarp(node.truePos);
        if (noise > 0) node.measPos += noise * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
        node.line = line++;
        s.nodes.push_back(node);
      }
  return s;
}

// Straight lines through the volume along x, y and z, measured through the warp.
inline TrackSet straightTracks(int samplesPerTrack = 30) {
  TrackSet set;
  set.source = "synthetic-tracks";
  struct L { int axis; Eigen::Vector3d c; };
  const L lines[] = {{0, {0, 100, 90}}, {1, {130, 0, 150}}, {2, {60, 170, 0}}, {0, {0, 50, 170}}};
  int t = 0;
  for (const auto& l : lines) {
    Track tr;
    tr.name = "L" + std::to_string(t++);
    tr.axis = l.axis;
    for (int s = 0; s < samplesPerTrack; ++s) {
      Eigen::Vector3d p = l.c;
      p[l.axis] = (l.axis == 2 ? 40 : 10) + s * (l.axis == 2 ? 160.0 : 220.0) / samplesPerTrack;
      TrackSample ts;
      ts.truth = p;
      ts.meas = analyticWarp(p);
      tr.samples.push_back(ts);
    }
    set.tracks.push_back(tr);
  }
  return set;
}

// Pseudo-random query points inside the measured volume.
inline std::vector<Eigen::Vector3d> queryPoints(int n, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i)
    out.push_back(analyticWarp({240 * u(rng), 240 * u(rng), 30 + 180 * u(rng)}));
  return out;
}

}  // namespace fieldcal::testing
