#include "fieldcal/runtime/corrector.h"

#include <Eigen/Geometry>

#include "fieldcal/base/parallel.h"
#include "fieldcal/base/rotation.h"
#include "fieldcal/model/local_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace fieldcal {

namespace {

constexpr std::size_t kPad = 8;  // one AVX-512 register of doubles

// 64-byte aligned array of doubles.
struct AlignedArray {
  double* data = nullptr;
  std::size_t size = 0;
  explicit AlignedArray(std::size_t n = 0) : size(n) {
    if (n) {
      data = static_cast<double*>(::operator new[](n * sizeof(double), std::align_val_t(64)));
      std::fill(data, data + n, 0.0);
    }
  }
  ~AlignedArray() {
    if (data) ::operator delete[](data, std::align_val_t(64));
  }
  AlignedArray(const AlignedArray&) = delete;
  AlignedArray& operator=(const AlignedArray&) = delete;
};

struct Sums {
  double x, y, z;
};

// Kernels as functions of the squared distance. Kept branch-free so the loop vectorises.
struct PhiHmq {
  static inline double eval(double d2, double r2, double) { return std::sqrt(d2 + r2); }
};
struct PhiRmq {
  static inline double eval(double d2, double r2, double) { return 1.0 / std::sqrt(d2 + r2); }
};
struct PhiMq {
  static inline double eval(double d2, double r2, double mu) { return std::pow(d2 + r2, mu); }
};
struct PhiR1 {
  static inline double eval(double d2, double, double) { return std::sqrt(d2); }
};
struct PhiR3 {
  static inline double eval(double d2, double, double) { return d2 * std::sqrt(d2); }
};

// The direct sum over padded structure-of-arrays centres. Padding entries have zero
// coefficients, so they add nothing.
template <class Phi>
__attribute__((always_inline)) inline Sums directSum(const double* __restrict cx,
                                                     const double* __restrict cy,
                                                     const double* __restrict cz,
                                                     const double* __restrict ax,
                                                     const double* __restrict ay,
                                                     const double* __restrict az, std::size_t n,
                                                     double x, double y, double z, double r2,
                                                     double mu) {
  double sx = 0, sy = 0, sz = 0;
#pragma omp simd reduction(+ : sx, sy, sz) aligned(cx, cy, cz, ax, ay, az : 64)
  for (std::size_t i = 0; i < n; ++i) {
    double dx = x - cx[i], dy = y - cy[i], dz = z - cz[i];
    double p = Phi::eval(dx * dx + dy * dy + dz * dz, r2, mu);
    sx += ax[i] * p;
    sy += ay[i] * p;
    sz += az[i] * p;
  }
  return {sx, sy, sz};
}

// One entry point per kernel and instruction set. The explicit target attributes (rather
// than target_clones) let the corrector choose, and tests force, each compiled path.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(FIELDCAL_NO_SIMD_DISPATCH)
#define FIELDCAL_HAVE_DISPATCH 1
#define FIELDCAL_TARGET_V3 __attribute__((target("avx2,fma")))
#define FIELDCAL_TARGET_V4 __attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma")))
#else
#define FIELDCAL_HAVE_DISPATCH 0
#define FIELDCAL_TARGET_V3
#define FIELDCAL_TARGET_V4
#endif

using SumFn = Sums (*)(const double*, const double*, const double*, const double*, const double*,
                       const double*, std::size_t, double, double, double, double, double);

#define FIELDCAL_DEFINE_SUM(NAME, ATTR, PHI)                                                  \
  ATTR Sums NAME(const double* cx, const double* cy, const double* cz, const double* ax,     \
                 const double* ay, const double* az, std::size_t n, double x, double y,      \
                 double z, double r2, double mu) {                                           \
    return directSum<PHI>(cx, cy, cz, ax, ay, az, n, x, y, z, r2, mu);                       \
  }
#define FIELDCAL_DEFINE_LEVEL(SUFFIX, ATTR)                 \
  FIELDCAL_DEFINE_SUM(sumHmq##SUFFIX, ATTR, PhiHmq)         \
  FIELDCAL_DEFINE_SUM(sumRmq##SUFFIX, ATTR, PhiRmq)         \
  FIELDCAL_DEFINE_SUM(sumMq##SUFFIX, ATTR, PhiMq)           \
  FIELDCAL_DEFINE_SUM(sumR1##SUFFIX, ATTR, PhiR1)           \
  FIELDCAL_DEFINE_SUM(sumR3##SUFFIX, ATTR, PhiR3)           \
  SumFn pick##SUFFIX(const Kernel& k) {                     \
    if (k.family == KernelFamily::Polyharmonic)             \
      return k.exponent == 1.0 ? sumR1##SUFFIX : sumR3##SUFFIX; \
    if (k.exponent == 0.5) return sumHmq##SUFFIX;           \
    if (k.exponent == -0.5) return sumRmq##SUFFIX;          \
    return sumMq##SUFFIX;                                   \
  }
FIELDCAL_DEFINE_LEVEL(Baseline, )
#if FIELDCAL_HAVE_DISPATCH
FIELDCAL_DEFINE_LEVEL(Avx2, FIELDCAL_TARGET_V3)
FIELDCAL_DEFINE_LEVEL(Avx512, FIELDCAL_TARGET_V4)
#endif
#undef FIELDCAL_DEFINE_LEVEL
#undef FIELDCAL_DEFINE_SUM

bool cpuSupports(SimdLevel level) {
  switch (level) {
    case SimdLevel::Auto:
    case SimdLevel::Baseline: return true;
#if FIELDCAL_HAVE_DISPATCH
    case SimdLevel::Avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdLevel::Avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl") && cpuSupports(SimdLevel::Avx2);
#else
    default: return false;
#endif
  }
  return false;
}

SimdLevel resolve(SimdLevel level) {
  if (level != SimdLevel::Auto) {
    if (!cpuSupports(level)) throw std::invalid_argument(std::string("this CPU or build cannot run SIMD level ") + simdLevelName(level));
    return level;
  }
  if (cpuSupports(SimdLevel::Avx512)) return SimdLevel::Avx512;
  if (cpuSupports(SimdLevel::Avx2)) return SimdLevel::Avx2;
  return SimdLevel::Baseline;
}

SumFn pickSum(const Kernel& k, SimdLevel level) {
#if FIELDCAL_HAVE_DISPATCH
  if (level == SimdLevel::Avx512) return pickAvx512(k);
  if (level == SimdLevel::Avx2) return pickAvx2(k);
#endif
  (void)level;
  return pickBaseline(k);
}

}  // namespace

// A partition-of-unity model (local_fit.h): each box's centres and coefficients as one
// padded, aligned run of the shared arrays, so a reading sums only the (at most 8) boxes
// whose weight is not zero there: O(nodes near the reading).
struct LocalRuns {
  std::vector<std::size_t> offset, padded;  // per box, into the arrays below
  std::vector<std::array<double, 12>> poly, gpoly;  // per box, row-major 4 x 3
  AlignedArray cx, cy, cz, ax, ay, az, gx, gy, gz;
  explicit LocalRuns(const Model& m)
      : LocalRuns(m, totalPadded(*m.local), m.orientation.has_value()) {}

 private:
  static std::size_t totalPadded(const LocalModel& l) {
    std::size_t t = 0;
    for (const auto& b : l.boxes) t += (b.nodes.size() + kPad - 1) / kPad * kPad;
    return t;
  }
  LocalRuns(const Model& m, std::size_t total, bool rot)
      : cx(total), cy(total), cz(total), ax(total), ay(total), az(total),
        gx(rot ? total : 0), gy(rot ? total : 0), gz(rot ? total : 0) {
    const LocalModel& l = *m.local;
    std::size_t at = 0;
    for (const auto& b : l.boxes) {
      offset.push_back(at);
      padded.push_back((b.nodes.size() + kPad - 1) / kPad * kPad);
      std::array<double, 12> p{}, q{};
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 3; ++c) {
          p[size_t(3 * r + c)] = b.polyCoefficients(r, c);
          q[size_t(3 * r + c)] = b.rotationPolyCoefficients(r, c);
        }
      poly.push_back(p);
      gpoly.push_back(q);
      for (std::size_t i = 0; i < b.nodes.size(); ++i) {
        const Eigen::Vector3d& c = m.centers[b.nodes[i]];
        cx.data[at + i] = c.x();
        cy.data[at + i] = c.y();
        cz.data[at + i] = c.z();
        ax.data[at + i] = b.coefficients[i].x();
        ay.data[at + i] = b.coefficients[i].y();
        az.data[at + i] = b.coefficients[i].z();
        if (rot && !b.rotationCoefficients.empty()) {
          gx.data[at + i] = b.rotationCoefficients[i].x();
          gy.data[at + i] = b.rotationCoefficients[i].y();
          gz.data[at + i] = b.rotationCoefficients[i].z();
        }
      }
      at += padded.back();
    }
  }
};

struct Corrector::Impl {
  Model model;
  std::size_t n = 0, padded = 0;
  AlignedArray cx, cy, cz, ax, ay, az;
  AlignedArray gx, gy, gz;  // orientation coefficients (empty without orientation)
  double gpoly[4][3] = {};
  Eigen::Quaterniond reference = Eigen::Quaterniond::Identity();
  bool hasRotation = false;
  double r2 = 0, mu = 0;
  double poly[4][3] = {};
  bool addInput = false;
  SumFn sum = nullptr;
  SimdLevel level = SimdLevel::Baseline;
  std::unique_ptr<LocalRuns> runs;  // a partition-of-unity model

  Impl(const Model& m, SimdLevel requested)
      : model(m),
        n(m.centers.size()),
        padded((n + kPad - 1) / kPad * kPad),
        cx(padded), cy(padded), cz(padded), ax(padded), ay(padded), az(padded),
        gx(m.orientation ? padded : 0), gy(m.orientation ? padded : 0), gz(m.orientation ? padded : 0) {
    if (m.orientation) {
      hasRotation = true;
      reference = m.orientation->reference;
      for (std::size_t i = 0; i < n; ++i) {
        gx.data[i] = m.orientation->coefficients[i].x();
        gy.data[i] = m.orientation->coefficients[i].y();
        gz.data[i] = m.orientation->coefficients[i].z();
      }
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 3; ++c) gpoly[r][c] = m.orientation->polyCoefficients(r, c);
    }
    for (std::size_t i = 0; i < n; ++i) {
      cx.data[i] = m.centers[i].x();
      cy.data[i] = m.centers[i].y();
      cz.data[i] = m.centers[i].z();
      ax.data[i] = m.coefficients[i].x();
      ay.data[i] = m.coefficients[i].y();
      az.data[i] = m.coefficients[i].z();
    }
    r2 = m.r2;
    mu = m.kernel.exponent;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 3; ++c) poly[r][c] = m.polyCoefficients(r, c);
    addInput = m.target == Target::Displacement;
    level = resolve(requested);
    sum = pickSum(m.kernel, level);
    if (m.local) runs = std::make_unique<LocalRuns>(m);
  }

  // A local model: the weighted sum of the boxes' interpolants (weights sum to 1).
  void correctLocal(const double* in, double* out, bool rotationField, double* g) const noexcept {
    const double x = in[0], y = in[1], z = in[2];
    std::size_t boxes[8];
    double weights[8];
    const int k = localWeights(*model.local, Eigen::Vector3d(x, y, z), boxes, weights);
    // A reading that is not finite has no box: NaN out, as the global sum gives.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double o[3] = {k ? 0.0 : nan, k ? 0.0 : nan, k ? 0.0 : nan};
    for (int i = 0; i < k; ++i) {
      const std::size_t b = boxes[i];
      const std::size_t at = runs->offset[b];
      const double w = weights[i];
      const bool rot = rotationField;
      const double* ex = rot ? runs->gx.data + at : runs->ax.data + at;
      const double* ey = rot ? runs->gy.data + at : runs->ay.data + at;
      const double* ez = rot ? runs->gz.data + at : runs->az.data + at;
      Sums s = sum(runs->cx.data + at, runs->cy.data + at, runs->cz.data + at, ex, ey, ez, runs->padded[b], x, y,
                   z, r2, mu);
      const std::array<double, 12>& p = rot ? runs->gpoly[b] : runs->poly[b];
      const double v[3] = {s.x, s.y, s.z};
      for (int c = 0; c < 3; ++c)
        o[c] += w * (v[c] + p[size_t(c)] + p[size_t(3 + c)] * x + p[size_t(6 + c)] * y + p[size_t(9 + c)] * z);
    }
    if (rotationField) {
      g[0] = o[0], g[1] = o[1], g[2] = o[2];
      return;
    }
    for (int c = 0; c < 3; ++c) out[c] = o[c] + (addInput ? in[c] : 0.0);
  }

  void correct(const double* in, double* out) const noexcept {
    if (runs) {
      correctLocal(in, out, false, nullptr);
      return;
    }
    const double x = in[0], y = in[1], z = in[2];
    Sums s = sum(cx.data, cy.data, cz.data, ax.data, ay.data, az.data, padded, x, y, z, r2, mu);
    double o[3] = {s.x, s.y, s.z};
    for (int c = 0; c < 3; ++c) {
      o[c] += poly[0][c] + poly[1][c] * x + poly[2][c] * y + poly[3][c] * z;
      if (addInput) o[c] += in[c];
    }
    out[0] = o[0];
    out[1] = o[1];
    out[2] = o[2];
  }

  // G(p) as a quaternion: reference * exp(sum_i g_i phi_i + tail).
  Eigen::Quaterniond rotation(const double* in) const noexcept {
    if (runs) {
      double g[3];
      correctLocal(in, nullptr, true, g);
      return reference * rotationExp(Eigen::Vector3d(g[0], g[1], g[2]));
    }
    const double x = in[0], y = in[1], z = in[2];
    Sums s = sum(cx.data, cy.data, cz.data, gx.data, gy.data, gz.data, padded, x, y, z, r2, mu);
    Eigen::Vector3d g(s.x, s.y, s.z);
    for (int c = 0; c < 3; ++c) g[c] += gpoly[0][c] + gpoly[1][c] * x + gpoly[2][c] * y + gpoly[3][c] * z;
    return reference * rotationExp(g);
  }
};

const char* simdLevelName(SimdLevel level) {
  switch (level) {
    case SimdLevel::Auto: return "auto";
    case SimdLevel::Baseline: return "baseline";
    case SimdLevel::Avx2: return "avx2";
    case SimdLevel::Avx512: return "avx512";
  }
  return "auto";
}

Corrector::Corrector(const Model& model, SimdLevel level)
    : impl_(std::make_unique<Impl>(model, level)) {}
bool Corrector::supports(SimdLevel level) { return cpuSupports(level); }
SimdLevel Corrector::simdLevel() const noexcept { return impl_->level; }
Corrector::~Corrector() = default;
Corrector::Corrector(Corrector&&) noexcept = default;
Corrector& Corrector::operator=(Corrector&&) noexcept = default;

void Corrector::correct(const double in[3], double out[3]) const noexcept { impl_->correct(in, out); }

Eigen::Vector3d Corrector::correct(const Eigen::Vector3d& in) const noexcept {
  Eigen::Vector3d out;
  impl_->correct(in.data(), out.data());
  return out;
}

void Corrector::correctBatch(const double* in, double* out, std::size_t n, unsigned threads) const {
  ParallelOptions options;
  options.threads = threads;
  // Below a few thousand readings the thread start-up costs more than it saves.
  options.grain = 2048;
  parallelForRanges(n, options, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) impl_->correct(in + 3 * i, out + 3 * i);
  });
}

void Corrector::correctPose(const double inPos[3], const double inQuat[4], double outPos[3],
                            double outQuat[4]) const noexcept {
  Eigen::Quaterniond q(inQuat[0], inQuat[1], inQuat[2], inQuat[3]);
  Eigen::Quaterniond g = impl_->hasRotation ? impl_->rotation(inPos) : Eigen::Quaterniond::Identity();
  impl_->correct(inPos, outPos);
  Eigen::Quaterniond r = (g * q).normalized();
  // Keep the input's hemisphere (q and -q are one rotation): output continuous with input.
  if (r.coeffs().dot(q.coeffs()) < 0) r.coeffs() = -r.coeffs();
  outQuat[0] = r.w();
  outQuat[1] = r.x();
  outQuat[2] = r.y();
  outQuat[3] = r.z();
}

bool Corrector::hasOrientation() const noexcept { return impl_->hasRotation; }

std::size_t Corrector::centerCount() const noexcept { return impl_->n; }
const Model& Corrector::model() const noexcept { return impl_->model; }

}  // namespace fieldcal
