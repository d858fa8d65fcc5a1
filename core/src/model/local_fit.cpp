// The local (partition-of-unity) fit and its evaluation (model/local_fit.h; docs/METHOD.md
// "Past the dense limit").
#include "fieldcal/model/local_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/parallel.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/model/fit.h"

namespace fieldcal {

namespace {

// The C^2 bump of one axis: (1 - s^2)^3 with s in (-1, 1) across the support [lo, hi].
inline double bump(double x, double lo, double hi) {
  const double m = 0.5 * (lo + hi), hw = 0.5 * (hi - lo);
  const double s = (x - m) / hw;
  const double t = 1.0 - s * s;
  return t > 0 ? t * t * t : 0.0;
}

// The number of cells of the grid for a cubic cell size `c` (as layoutGrid counts them).
double cellCount(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double c) {
  const Eigen::Vector3d ext = hi - lo;
  const double maxE = ext.maxCoeff();
  double cells = 1;
  for (int a = 0; a < 3; ++a)
    if (ext[a] > 1e-6 * maxE) cells *= std::clamp(std::ceil(ext[a] / c - 1e-9), 1.0, 1000.0);
  return cells;
}

// The grid's lower corner, cell sizes and cell counts for a cubic cell size `c` over the
// bounds [lo, hi]. An axis thinner than a millionth of the largest extent (a planar
// snapshot) gets one cell of size c centred on it.
void layoutGrid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double c, LocalModel& m) {
  const Eigen::Vector3d ext = hi - lo;
  const double maxE = ext.maxCoeff();
  for (int a = 0; a < 3; ++a) {
    if (!(ext[a] > 1e-6 * maxE)) {
      m.dims[size_t(a)] = 1;
      m.cell[a] = c;
      m.origin[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * c;
      continue;
    }
    const double cells = std::ceil(ext[a] / c - 1e-9);
    m.dims[size_t(a)] = int(std::clamp(cells, 1.0, 1000.0));
    m.cell[a] = ext[a] / m.dims[size_t(a)];
    m.origin[a] = lo[a];
  }
  m.boxes.assign(std::size_t(m.dims[0]) * std::size_t(m.dims[1]) * std::size_t(m.dims[2]), LocalBox{});
  for (int k = 0; k < m.dims[2]; ++k)
    for (int j = 0; j < m.dims[1]; ++j)
      for (int i = 0; i < m.dims[0]; ++i) {
        LocalBox& b = m.boxes[localBoxIndex(m, i, j, k)];
        const Eigen::Vector3d ijk(i, j, k);
        b.lower = m.origin + ((ijk.array() - m.overlap) * m.cell.array()).matrix();
        b.upper = m.origin + ((ijk.array() + 1.0 + m.overlap) * m.cell.array()).matrix();
      }
}

// The boxes whose support contains `p` (closed), by their stored bounds.
template <class F>
void forBoxesContaining(const LocalModel& m, const Eigen::Vector3d& p, F&& f) {
  int range[3][2];
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - m.origin[a]) / m.cell[a];
    const int i = int(std::clamp(std::floor(u), -2.0, double(m.dims[size_t(a)]) + 1));
    range[a][0] = std::max(0, i - 1);
    range[a][1] = std::min(m.dims[size_t(a)] - 1, i + 1);
  }
  for (int k = range[2][0]; k <= range[2][1]; ++k)
    for (int j = range[1][0]; j <= range[1][1]; ++j)
      for (int i = range[0][0]; i <= range[0][1]; ++i) {
        const std::size_t b = localBoxIndex(m, i, j, k);
        const LocalBox& box = m.boxes[b];
        if ((p.array() >= box.lower.array()).all() && (p.array() <= box.upper.array()).all()) f(b);
      }
}

// Members of each box: the nodes in its support.
void assignMembers(const std::vector<Eigen::Vector3d>& pts, LocalModel& m) {
  for (auto& b : m.boxes) b.nodes.clear();
  for (std::size_t n = 0; n < pts.size(); ++n)
    forBoxesContaining(m, pts[n], [&](std::size_t b) { m.boxes[b].nodes.push_back(std::uint32_t(n)); });
}

double meanMembers(const LocalModel& m) {
  std::size_t sum = 0, used = 0;
  for (const auto& b : m.boxes)
    if (!b.nodes.empty()) sum += b.nodes.size(), ++used;
  return used ? double(sum) / double(used) : 0.0;
}

}  // namespace

double meanNearestNeighbourDistance(const std::vector<Eigen::Vector3d>& pts) {
  const std::size_t n = pts.size();
  if (n < 2) return 0.0;
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d ext = hi - lo;
  const double maxE = std::max(ext.maxCoeff(), 1e-300);
  // A cell for about one point on the occupied dimensions.
  int dimsUsed = 0;
  double vol = 1;
  for (int a = 0; a < 3; ++a)
    if (ext[a] > 1e-6 * maxE) vol *= ext[a], ++dimsUsed;
  const double c = std::max(std::pow(vol / double(n), 1.0 / std::max(1, dimsUsed)), maxE * 1e-6);
  auto key = [&](long i, long j, long k) { return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L); };
  auto cellOf = [&](const Eigen::Vector3d& p, long out[3]) {
    for (int a = 0; a < 3; ++a) out[a] = long(std::floor((p[a] - lo[a]) / c));
  };
  std::unordered_map<long, std::vector<std::uint32_t>> grid;
  grid.reserve(n * 2);
  for (std::size_t i = 0; i < n; ++i) {
    long q[3];
    cellOf(pts[i], q);
    grid[key(q[0], q[1], q[2])].push_back(std::uint32_t(i));
  }
  const long maxRing = long(std::ceil(maxE / c)) + 1;
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    long q[3];
    cellOf(pts[i], q);
    double best = std::numeric_limits<double>::infinity();
    for (long r = 0; r <= maxRing; ++r) {
      // The shell of cells at Chebyshev distance r.
      for (long dk = -r; dk <= r; ++dk)
        for (long dj = -r; dj <= r; ++dj)
          for (long di = -r; di <= r; ++di) {
            if (std::max({std::labs(di), std::labs(dj), std::labs(dk)}) != r) continue;
            auto it = grid.find(key(q[0] + di, q[1] + dj, q[2] + dk));
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second)
              if (j != i) best = std::min(best, (pts[i] - pts[j]).squaredNorm());
          }
      // Every point beyond this shell is at least r * c away.
      if (best <= (double(r) * c) * (double(r) * c)) break;
    }
    sum += std::sqrt(best);
  }
  return sum / double(n);
}

int localWeights(const LocalModel& m, const Eigen::Vector3d& p, std::size_t boxes[8], double weights[8]) {
  // The reading as its nearest point of the grid; per axis its cell and the neighbour on
  // the side of the cell it lies in (with overlap < 0.5 no other box reaches it).
  if (!p.allFinite()) return 0;  // no box: the callers answer NaN
  Eigen::Vector3d x;
  int first[3], count[3];
  for (int a = 0; a < 3; ++a) {
    const double top = m.origin[a] + m.dims[size_t(a)] * m.cell[a];
    x[a] = std::clamp(p[a], m.origin[a], top);
    const double u = (x[a] - m.origin[a]) / m.cell[a];
    const int i = std::clamp(int(std::floor(u)), 0, m.dims[size_t(a)] - 1);
    const bool upperHalf = u - i >= 0.5;
    first[a] = upperHalf ? i : std::max(0, i - 1);
    count[a] = (upperHalf ? i + 1 < m.dims[size_t(a)] : i > 0) ? 2 : 1;
  }
  int n = 0;
  double total = 0;
  for (int dk = 0; dk < count[2]; ++dk)
    for (int dj = 0; dj < count[1]; ++dj)
      for (int di = 0; di < count[0]; ++di) {
        const std::size_t b = localBoxIndex(m, first[0] + di, first[1] + dj, first[2] + dk);
        const LocalBox& box = m.boxes[b];
        const double w = bump(x.x(), box.lower.x(), box.upper.x()) * bump(x.y(), box.lower.y(), box.upper.y()) *
                         bump(x.z(), box.lower.z(), box.upper.z());
        if (!(w > 0)) continue;
        boxes[n] = b;
        weights[n] = w;
        total += w;
        ++n;
      }
  for (int i = 0; i < n; ++i) weights[i] /= total;
  return n;
}

Eigen::Vector3d evaluateLocalBox(const Model& model, std::size_t b, const Eigen::Vector3d& p) {
  const LocalBox& box = model.local->boxes[b];
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < box.nodes.size(); ++i)
    sum += box.coefficients[i] * model.kernel((p - model.centers[box.nodes[i]]).squaredNorm(), model.r2);
  sum += box.polyCoefficients.row(0).transpose();
  sum += box.polyCoefficients.bottomRows<3>().transpose() * p;
  if (model.target == Target::Displacement) sum += p;
  return sum;
}

Eigen::Vector3d evaluateLocalBoxRotation(const Model& model, std::size_t b, const Eigen::Vector3d& p) {
  const LocalBox& box = model.local->boxes[b];
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  if (box.rotationCoefficients.empty()) return g;
  for (std::size_t i = 0; i < box.nodes.size(); ++i)
    g += box.rotationCoefficients[i] * model.kernel((p - model.centers[box.nodes[i]]).squaredNorm(), model.r2);
  g += box.rotationPolyCoefficients.row(0).transpose();
  g += box.rotationPolyCoefficients.bottomRows<3>().transpose() * p;
  return g;
}

LocalModel planLocalBoxes(const std::vector<Eigen::Vector3d>& pts, const LocalFitOptions& o) {
  if (pts.size() < 2) throw FitError("a local fit needs at least two nodes");
  if (!(o.overlap > 0 && o.overlap < 0.5)) throw FitError("the boxes' overlap must be between 0 and 0.5 cells");
  Eigen::Vector3d lo = pts[0], hi = pts[0];
  for (const auto& p : pts) {
    if (!p.allFinite()) throw FitError("a measured point is not finite");
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  const double maxE = (hi - lo).maxCoeff();
  if (!(maxE > 0)) throw FitError("the measured points coincide");
  LocalModel m;
  m.overlap = o.overlap;
  // Bisection on log(cell size): the mean support count grows with the cell. From one box
  // over everything down to cells of a thousandth of the extent.
  double cLo = maxE / 1000, cHi = maxE * 1.000001;
  const double target = double(std::max<std::size_t>(o.targetBoxNodes, o.minBoxNodes));
  layoutGrid(lo, hi, cHi, m);
  assignMembers(pts, m);
  if (meanMembers(m) > target) {
    for (int it = 0; it < 30; ++it) {
      const double c = std::sqrt(cLo * cHi);
      if (cellCount(lo, hi, c) > double(kMaxLocalBoxes)) {  // never lay out more boxes than a file may hold
        cLo = c;
        continue;
      }
      layoutGrid(lo, hi, c, m);
      assignMembers(pts, m);
      (meanMembers(m) > target ? cHi : cLo) = c;
    }
    layoutGrid(lo, hi, cHi, m);
    assignMembers(pts, m);
  }
  // Boxes with too few nodes take the nearest ones to their centre; a layout that would
  // then list the nodes too often is refused before that work.
  const std::size_t minNodes = std::min(o.minBoxNodes, pts.size());
  std::size_t planned = 0;
  for (const auto& b : m.boxes) planned += std::max(b.nodes.size(), minNodes);
  if (planned > kMaxLocalMembershipsPerNode * pts.size())
    throw FitError("the nodes are spread too unevenly for the local fit's uniform grid of boxes (" +
                   std::to_string(m.boxes.size()) + " boxes would list " + std::to_string(planned) +
                   " memberships for " + std::to_string(pts.size()) + " nodes)");
  std::vector<std::uint32_t> order(pts.size());
  for (auto& b : m.boxes) {
    if (b.nodes.size() >= minNodes) continue;
    const Eigen::Vector3d centre = 0.5 * (b.lower + b.upper);
    std::iota(order.begin(), order.end(), 0u);
    std::partial_sort(order.begin(), order.begin() + long(minNodes), order.end(), [&](std::uint32_t a, std::uint32_t c) {
      const double da = (pts[a] - centre).squaredNorm(), dc = (pts[c] - centre).squaredNorm();
      return da < dc || (da == dc && a < c);
    });
    std::vector<std::uint32_t> merged(b.nodes);
    merged.insert(merged.end(), order.begin(), order.begin() + long(minNodes));
    std::sort(merged.begin(), merged.end());
    merged.erase(std::unique(merged.begin(), merged.end()), merged.end());
    b.nodes = std::move(merged);
  }
  std::size_t memberships = 0;
  for (const auto& b : m.boxes) memberships += b.nodes.size();
  if (memberships > kMaxLocalMembershipsPerNode * pts.size())
    throw FitError("the nodes are spread too unevenly for the local fit's uniform grid of boxes (" +
                   std::to_string(m.boxes.size()) + " boxes list " + std::to_string(memberships) + " memberships for " +
                   std::to_string(pts.size()) + " nodes)");
  return m;
}

namespace {

// The orientation chart of the whole model: rotation vectors about the nodes' mean error,
// so that every box's field is in the same chart and the blend is a blend of vectors.
struct OrientationChart {
  Eigen::Quaterniond reference = Eigen::Quaterniond::Identity();
  std::vector<Eigen::Vector3d> g;  // per node, log(reference^-1 error)
};

OrientationChart orientationChart(const LocalNodes& nodes) {
  OrientationChart chart;
  const std::size_t n = nodes.measured.size();
  std::vector<Eigen::Quaterniond> errors;
  errors.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!nodes.measuredOrientations[i].coeffs().allFinite() || !nodes.trueOrientations[i].coeffs().allFinite())
      throw FitError("node " + std::to_string(i + 1) + " has a non-finite orientation");
    errors.push_back(nodes.trueOrientations[i].normalized() * nodes.measuredOrientations[i].normalized().conjugate());
  }
  chart.reference = meanRotation(errors);
  chart.g.reserve(n);
  for (const auto& e : errors) chart.g.push_back(rotationLog(chart.reference.conjugate() * e));
  return chart;
}

// Box b's own dense fit (its FitProblem validates its nodes), and of the orientation's
// rotation vectors with the same basis when `g` has them; then its values at its nodes.
FitDiagnostics fitBox(const LocalNodes& nodes, const FitOptions& options, const std::vector<Eigen::Vector3d>& g,
                      Model& model, std::size_t b) {
  const bool withRot = !g.empty();
  LocalBox& box = model.local->boxes[b];
  std::vector<Eigen::Vector3d> P, Q;
  P.reserve(box.nodes.size()), Q.reserve(box.nodes.size());
  for (std::uint32_t i : box.nodes) P.push_back(nodes.measured[i]), Q.push_back(nodes.truth[i]);
  FitOptions o = options;
  FitResult r;
  {
    FitProblem problem(P, Q);
    if (o.tailInPlane && !problem.planar() && !problem.measuredCoplanar()) o.tailInPlane = false;
    r = problem.fit(o);
  }
  box.coefficients = std::move(r.model.coefficients);
  box.polyCoefficients = r.model.polyCoefficients;
  if (withRot) {
    // The rotation vectors g_i, fitted as a displacement with the same basis.
    std::vector<Eigen::Vector3d> G(P);
    for (std::size_t k = 0; k < P.size(); ++k) G[k] += g[box.nodes[k]];
    FitOptions og = o;
    og.target = Target::Displacement;
    FitResult rg = FitProblem(P, std::move(G)).fit(og);
    box.rotationCoefficients = std::move(rg.model.coefficients);
    box.rotationPolyCoefficients = rg.model.polyCoefficients;
  }
  box.nodeValues.clear();
  box.rotationNodeValues.clear();
  for (std::uint32_t i : box.nodes) {
    box.nodeValues.push_back(evaluateLocalBox(model, b, nodes.measured[i]));
    if (withRot) box.rotationNodeValues.push_back(evaluateLocalBoxRotation(model, b, nodes.measured[i]));
  }
  return r.diagnostics;
}

// The whole fit's diagnostics from its boxes': the worst residual and rcond, the RMS
// residual over all memberships, and the boxes' sizes.
void summarise(const LocalModel& local, const std::vector<FitDiagnostics>& diag, LocalFitResult& out) {
  FitDiagnostics& d = out.fit.diagnostics;
  d.rcond = std::numeric_limits<double>::infinity();
  double sq = 0;
  std::size_t count = 0;
  out.minBoxNodes = std::numeric_limits<std::size_t>::max();
  for (std::size_t b = 0; b < local.boxes.size(); ++b) {
    d.maxNodeResidual = std::max(d.maxNodeResidual, diag[b].maxNodeResidual);
    const std::size_t k = local.boxes[b].nodes.size();
    sq += diag[b].rmsNodeResidual * diag[b].rmsNodeResidual * double(k);
    count += k;
    d.rcond = std::min(d.rcond, diag[b].rcond);
    out.minBoxNodes = std::min(out.minBoxNodes, k);
    out.maxBoxNodes = std::max(out.maxBoxNodes, k);
  }
  d.rmsNodeResidual = count ? std::sqrt(sq / double(count)) : 0.0;
  out.boxCount = local.boxes.size();
  out.meanBoxNodes = local.boxes.empty() ? 0.0 : double(count) / double(local.boxes.size());
}

}  // namespace

LocalFitResult fitLocal(const LocalNodes& nodes, const FitOptions& options, const LocalFitOptions& lo) {
  const std::size_t n = nodes.measured.size();
  if (nodes.truth.size() != n) throw FitError("measured and true points differ in number");
  const bool withRot = nodes.hasOrientations();
  if (withRot && (nodes.measuredOrientations.size() != n || nodes.trueOrientations.size() != n))
    throw FitError("orientations must be given for every node");
  for (std::size_t i = 0; i < n; ++i)
    if (!nodes.truth[i].allFinite()) throw FitError("node " + std::to_string(i + 1) + " has a non-finite true point");
  const OrientationChart chart = withRot ? orientationChart(nodes) : OrientationChart{};

  LocalFitResult out;
  Model& model = out.fit.model;
  model.form = ModelForm::Interpolant;
  model.kernel = options.kernel;
  model.r2 = options.kernel.usesR2() ? options.r2 : 0.0;
  model.target = options.target;
  model.poly = options.poly;
  model.smoothing = options.smoothing;
  model.centers = nodes.measured;
  model.coefficients.assign(n, Eigen::Vector3d::Zero());
  model.local = planLocalBoxes(nodes.measured, lo);
  if (withRot) {
    OrientationModel om;
    om.reference = chart.reference;
    om.coefficients.assign(n, Eigen::Vector3d::Zero());
    model.orientation = std::move(om);
  }
  LocalModel& local = *model.local;

  // The boxes' fits, in parallel, each writing only its own box and diagnostics.
  std::vector<FitDiagnostics> diag(local.boxes.size());
  ParallelOptions parallel;
  parallel.threads = lo.threads;
  parallel.cancel = lo.cancel;
  parallel.stopOnError = true;  // one box that cannot be fitted fails the whole fit
  parallelFor(local.boxes.size(), parallel, [&](std::size_t b) {
    try {
      diag[b] = fitBox(nodes, options, chart.g, model, b);
    } catch (const FitError& e) {
      throw FitError("box " + std::to_string(b) + " of the local fit (" + std::to_string(local.boxes[b].nodes.size()) +
                         " nodes): " + e.what(),
                     e.remedy());
    }
  });
  summarise(local, diag, out);
  out.meanNodeSpacing = meanNearestNeighbourDistance(nodes.measured);
  return out;
}

}  // namespace fieldcal
