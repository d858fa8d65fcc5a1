// The local (partition-of-unity) fit for snapshots past the dense limit (docs/METHOD.md
// "Past the dense limit"): overlapping boxes on a uniform grid, each a small dense fit
// (FitProblem::fit on the box's nodes), blended by Shepard-normalised C^2 bumps. The model
// it returns is a Model with `local` set (model.h), evaluated by Model::evaluate and the
// Corrector in O(nodes near the reading).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <atomic>
#include <cstddef>
#include <optional>
#include <vector>

#include "fieldcal/model/model.h"

namespace fieldcal {

// The largest snapshot fitted by one dense global interpolant. The dense fit holds the
// (N + 4)^2 system and its factor, about 2 N^2 doubles: 400 MB at N = 5000, 6.4 GB at the
// file cap of 20 000 nodes (a choice of the model also blocks of the inverse). Past this the fit is local (the
// command line's --local asks for it below), whose boxes hold a few hundred nodes each.
inline constexpr std::size_t kDenseFitLimit = 5000;

// The boxes of a local model list each node this many times at most, on average (with the
// default overlap 0.3 a node is in 1.6^3 = 4.1 boxes on average): a layout with more (nodes
// in far-apart clusters, whose uniform grid is mostly empty boxes) is refused by the fit,
// and a file with more by the loader, which bounds a file's size by it.
inline constexpr std::size_t kMaxLocalMembershipsPerNode = 6;
// The most boxes a local model has (the fit never lays out more; the loader refuses more).
inline constexpr std::size_t kMaxLocalBoxes = 100000;

// The nodes a local fit interpolates: what a FitProblem holds, for any size.
struct LocalNodes {
  std::vector<Eigen::Vector3d> measured, truth;
  // Orientations (both or neither, one per node): the orientation error is fitted too.
  std::vector<Eigen::Quaterniond> measuredOrientations, trueOrientations;
  bool hasOrientations() const { return !measuredOrientations.empty(); }
};

// How the boxes are laid out.
struct LocalFitOptions {
  // Nodes a box's support holds, on average over the boxes with nodes: the cell size is
  // chosen (by bisection) so that the mean is close to this.
  std::size_t targetBoxNodes = 400;
  // A box with fewer nodes than this in its support (sparse corners, holes) takes the
  // nearest nodes to its centre up to this count: every box can be fitted.
  std::size_t minBoxNodes = 60;
  double overlap = 0.3;  // in cells, each side (0 < overlap < 0.5)
  unsigned threads = 0;  // 0: all cores
  // Polled between boxes: once it is true, fitLocal throws FitCancelled.
  const std::atomic<bool>* cancel = nullptr;
};

struct LocalFitResult {
  FitResult fit;           // model.local set; diagnostics: worst over the boxes
  double meanNodeSpacing;  // h over all nodes
  std::size_t boxCount = 0, minBoxNodes = 0, maxBoxNodes = 0;
  double meanBoxNodes = 0;
};

// The mean nearest-neighbour distance of `points` (a uniform hash grid: O(N) for
// lattice-like data).
double meanNearestNeighbourDistance(const std::vector<Eigen::Vector3d>& points);

// Lays out the boxes over `nodes.measured` (centres, bounds and members; no fits).
LocalModel planLocalBoxes(const std::vector<Eigen::Vector3d>& measured, const LocalFitOptions& options);

// Fits every box with `options` (kernel, R^2, target, tail, smoothing; tailInPlane only
// where the box's own nodes allow it) and returns the blended model. Throws FitError when
// the nodes are invalid or a box's system is singular.
LocalFitResult fitLocal(const LocalNodes& nodes, const FitOptions& options,
                        const LocalFitOptions& local = {});

// The blending weights of `local` at `p`: the boxes with a non-zero weight (at most 8
// when overlap < 0.5) and their Shepard-normalised weights, which sum to 1. Returns the
// count. The reading is weighted as its nearest point in the grid, so the weights never
// all vanish and a reading outside is corrected by the boundary boxes; 0 only for a
// reading that is not finite.
int localWeights(const LocalModel& local, const Eigen::Vector3d& p, std::size_t boxes[8], double weights[8]);

// The index of box (i, j, k).
inline std::size_t localBoxIndex(const LocalModel& m, int i, int j, int k) {
  return std::size_t(i) + std::size_t(m.dims[0]) * (std::size_t(j) + std::size_t(m.dims[1]) * std::size_t(k));
}

// Box b's interpolant (displacement or position, as the model's target) at p, and its
// orientation field's rotation vector in the model's chart.
Eigen::Vector3d evaluateLocalBox(const Model& model, std::size_t box, const Eigen::Vector3d& p);
Eigen::Vector3d evaluateLocalBoxRotation(const Model& model, std::size_t box, const Eigen::Vector3d& p);

}  // namespace fieldcal
