// The interpolation error of a baked table against the calibration (interpolation_error.h).
#include "fieldcal/bake/interpolation_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fieldcal/base/parallel.h"

namespace fieldcal::bake {

namespace {
// Offsets of the 7 samples of a cell, in steps: components 0 or 1/2, all but (0, 0, 0).
constexpr int kOffsets[7][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};

std::size_t cellCount(const Grid& g) {
  return std::size_t(g.dims[0] - 1) * std::size_t(g.dims[1] - 1) * std::size_t(g.dims[2] - 1);
}

// Sample `id` = cell * 7 + offset, cells counted with i fastest.
Eigen::Vector3d refinedSample(const Grid& g, std::size_t id) {
  const std::size_t cell = id / 7, o = id % 7;
  const std::size_t ci = std::size_t(g.dims[0] - 1), cj = std::size_t(g.dims[1] - 1);
  const int i = int(cell % ci), j = int((cell / ci) % cj), k = int(cell / (ci * cj));
  return g.origin +
         g.step * Eigen::Vector3d(i + 0.5 * kOffsets[o][0], j + 0.5 * kOffsets[o][1], k + 0.5 * kOffsets[o][2]);
}

// Signed distance of p from the plane through a, b, c (normal (b - a) x (c - a)), as
// OpenCOVER's VRTracker::dis_pn_pt computes it; 0 for a degenerate plane.
double planeDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& p) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area = n.norm();
  return area != 0 ? n.dot(p - a) / area : 0.0;
}
}  // namespace

std::vector<Eigen::Vector3d> refinedSamples(const Grid& grid) {
  std::vector<Eigen::Vector3d> s(cellCount(grid) * 7);
  for (std::size_t id = 0; id < s.size(); ++id) s[id] = refinedSample(grid, id);
  return s;
}

Eigen::Vector3d interpolateTrilinear(const Grid& grid, const std::vector<Eigen::Vector3d>& values,
                                     const Eigen::Vector3d& q) {
  int c[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const double u = (q[a] - grid.origin[a]) / grid.step;
    c[a] = std::clamp(int(std::floor(u)), 0, grid.dims[a] - 2);
    t[a] = u - c[a];
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int dk = 0; dk < 2; ++dk)
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const double w = (di ? t[0] : 1 - t[0]) * (dj ? t[1] : 1 - t[1]) * (dk ? t[2] : 1 - t[2]);
        sum += w * values[grid.index(c[0] + di, c[1] + dj, c[2] + dk)];
      }
  return sum;
}

Eigen::Vector3d interpolateOpenCover(const Table& table, const Eigen::Vector3d& q, const Eigen::Vector3d& trueGuess) {
  const Grid& g = table.grid;
  auto reading = [&](int i, int j, int k) -> const Eigen::Vector3d& { return table.values[g.index(i, j, k)]; };
  // The nearest interior row (OpenCOVER: find_closest_g_point, borders excluded; the first
  // minimum in i, j, k order).
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const int guess = std::clamp(int(std::lround((trueGuess[a] - g.origin[a]) / g.step)), 1, g.dims[a] - 2);
    lo[a] = std::max(1, guess - 2);
    hi[a] = std::min(g.dims[a] - 2, guess + 2);
  }
  int cl[3] = {lo[0], lo[1], lo[2]};
  double best = std::numeric_limits<double>::infinity();
  for (int i = lo[0]; i <= hi[0]; ++i)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const double d = (q - reading(i, j, k)).norm();
        if (d < best) {
          best = d;
          cl[0] = i;
          cl[1] = j;
          cl[2] = k;
        }
      }
  // The first of the 8 cells around it whose face planes enclose q, in OpenCOVER's order
  // (di, then dj, then dk from -1 to +1); when none does, the last one tried (+1, +1, +1).
  double da[3] = {0, 0, 0}, db[3] = {0, 0, 0};
  int d[3] = {1, 1, 1};
  for (int octant = 0; octant < 8; ++octant) {
    d[0] = (octant & 4) ? 1 : -1;
    d[1] = (octant & 2) ? 1 : -1;
    d[2] = (octant & 1) ? 1 : -1;
    const int i0 = cl[0], j0 = cl[1], k0 = cl[2], i1 = i0 + d[0], j1 = j0 + d[1], k1 = k0 + d[2];
    const Eigen::Vector3d& p000 = reading(i0, j0, k0);
    const Eigen::Vector3d& p001 = reading(i0, j0, k1);
    const Eigen::Vector3d& p010 = reading(i0, j1, k0);
    const Eigen::Vector3d& p011 = reading(i0, j1, k1);
    const Eigen::Vector3d& p100 = reading(i1, j0, k0);
    const Eigen::Vector3d& p101 = reading(i1, j0, k1);
    const Eigen::Vector3d& p110 = reading(i1, j1, k0);
    da[2] = planeDistance(p000, p100, p010, q);
    da[1] = planeDistance(p000, p001, p100, q);
    da[0] = planeDistance(p000, p010, p001, q);
    db[2] = planeDistance(p001, p101, p011, q);
    db[1] = planeDistance(p010, p011, p110, q);
    db[0] = planeDistance(p100, p110, p101, q);
    if (da[0] * db[0] <= 0 && da[1] * db[1] <= 0 && da[2] * db[2] <= 0) break;
  }
  // Along each axis the true coordinate is linear in da / (da - db) (OpenCOVER divides
  // without a check; a degenerate cell gives 0 here).
  const Eigen::Vector3d t0 = g.point(cl[0], cl[1], cl[2]);
  Eigen::Vector3d out;
  for (int a = 0; a < 3; ++a) {
    const double denom = da[a] - db[a];
    const double dr = denom != 0 ? da[a] / denom : 0.0;
    out[a] = t0[a] + d[a] * g.step * dr;
  }
  return out;
}

InterpolationError estimateError(const Table& table, const FrameField& field, const Box& readingBox,
                                 unsigned threads) {
  InterpolationError r;
  r.method = table.format == Format::Covise ? "opencover" : "trilinear";
  // Covise: the table's grid is in true space; sample reading space on a grid with its step.
  const Grid samplesGrid =
      table.format == Format::Covise ? gridOverBox(readingBox, table.grid.step, 4 * kMaxBakePoints) : table.grid;
  const std::size_t total = cellCount(samplesGrid) * 7;
  double sumSq = 0;
  // In chunks, so that the samples never take more memory than the table.
  const std::size_t chunk = 1 << 16;
  std::vector<Eigen::Vector3d> q, kept;
  std::vector<char> inside;
  std::vector<double> err;
  for (std::size_t start = 0; start < total; start += chunk) {
    const std::size_t m = std::min(chunk, total - start);
    q.resize(m);
    inside.assign(m, 0);
    for (std::size_t i = 0; i < m; ++i) q[i] = refinedSample(samplesGrid, start + i);
    parallelForRanges(m, {threads, kBakeGrain}, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) inside[i] = field.trusted(q[i]) ? 1 : 0;
    });
    kept.clear();
    for (std::size_t i = 0; i < m; ++i)
      if (inside[i]) kept.push_back(q[i]);
    const std::vector<Eigen::Vector3d> truth = field.correct(kept, threads);
    err.assign(kept.size(), 0.0);
    parallelForRanges(kept.size(), {threads, kBakeGrain}, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        Eigen::Vector3d got;
        switch (table.format) {
          case Format::Covise: got = interpolateOpenCover(table, kept[i], truth[i]); break;
          case Format::Mha: got = kept[i] + interpolateTrilinear(table.grid, table.values, kept[i]); break;
          case Format::VrJuggler: got = interpolateTrilinear(table.grid, table.values, kept[i]); break;
        }
        err[i] = (got - truth[i]).norm();
      }
    });
    for (std::size_t i = 0; i < kept.size(); ++i) {
      sumSq += err[i] * err[i];
      if (err[i] > r.max || r.samples + i == 0) {
        r.max = err[i];
        r.maxAt = kept[i];
      }
    }
    r.samples += kept.size();
  }
  r.rms = r.samples ? std::sqrt(sumSq / double(r.samples)) : 0.0;
  return r;
}

}  // namespace fieldcal::bake
