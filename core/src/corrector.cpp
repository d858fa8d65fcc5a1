#include "fieldcal/corrector.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <thread>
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

// One entry point per kernel, compiled for several instruction sets; the loader picks the
// best for the running CPU (GCC function multi-versioning), so one binary is fast on
// AVX2 and AVX-512 machines alike.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(FIELDCAL_NO_FMV)
#define FIELDCAL_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define FIELDCAL_CLONES
#endif

#define FIELDCAL_DEFINE_SUM(NAME, PHI)                                                        \
  FIELDCAL_CLONES Sums NAME(const double* cx, const double* cy, const double* cz,            \
                            const double* ax, const double* ay, const double* az,            \
                            std::size_t n, double x, double y, double z, double r2,          \
                            double mu) {                                                     \
    return directSum<PHI>(cx, cy, cz, ax, ay, az, n, x, y, z, r2, mu);                       \
  }
FIELDCAL_DEFINE_SUM(sumHmq, PhiHmq)
FIELDCAL_DEFINE_SUM(sumRmq, PhiRmq)
FIELDCAL_DEFINE_SUM(sumMq, PhiMq)
FIELDCAL_DEFINE_SUM(sumR1, PhiR1)
FIELDCAL_DEFINE_SUM(sumR3, PhiR3)
#undef FIELDCAL_DEFINE_SUM

using SumFn = Sums (*)(const double*, const double*, const double*, const double*, const double*,
                       const double*, std::size_t, double, double, double, double, double);

SumFn pickSum(const Kernel& k) {
  if (k.family == KernelFamily::Polyharmonic) return k.exponent == 1.0 ? sumR1 : sumR3;
  if (k.exponent == 0.5) return sumHmq;
  if (k.exponent == -0.5) return sumRmq;
  return sumMq;
}

}  // namespace

struct Corrector::Impl {
  Model model;
  std::size_t n = 0, padded = 0;
  AlignedArray cx, cy, cz, ax, ay, az;
  double r2 = 0, mu = 0;
  double poly[4][3] = {};
  bool addInput = false;
  SumFn sum = nullptr;

  explicit Impl(const Model& m)
      : model(m),
        n(m.centers.size()),
        padded((n + kPad - 1) / kPad * kPad),
        cx(padded), cy(padded), cz(padded), ax(padded), ay(padded), az(padded) {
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
    sum = pickSum(m.kernel);
  }

  void correct(const double* in, double* out) const noexcept {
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
};

Corrector::Corrector(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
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
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  // Below a few thousand readings the thread start-up costs more than it saves.
  std::size_t useful = std::max<std::size_t>(1, n / 2048);
  threads = unsigned(std::min<std::size_t>(threads, useful));
  auto run = [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) impl_->correct(in + 3 * i, out + 3 * i);
  };
  if (threads <= 1) {
    run(0, n);
    return;
  }
  std::vector<std::thread> pool;
  std::size_t chunk = (n + threads - 1) / threads;
  for (unsigned t = 1; t < threads; ++t) {
    std::size_t b = t * chunk, e = std::min(n, b + chunk);
    if (b < e) pool.emplace_back(run, b, e);
  }
  run(0, std::min(n, chunk));
  for (auto& th : pool) th.join();
}

std::size_t Corrector::centerCount() const noexcept { return impl_->n; }
const Model& Corrector::model() const noexcept { return impl_->model; }

}  // namespace fieldcal
