#include "fieldcal/select/kfold.h"

#include <Eigen/Dense>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>

#include "fieldcal/base/errors.h"
#include "fieldcal/select/r2_select.h"
#include "fieldcal/model/simple_models.h"

namespace fieldcal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// SplitMix64 (Steele, Lea, Flood 2014): specified bit for bit, unlike std::shuffle.
std::uint64_t splitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double meanLength(const Eigen::MatrixXd& rows) {
  double sum = 0;
  for (long r = 0; r < rows.rows(); ++r) sum += rows.row(r).norm();
  return rows.rows() > 0 ? sum / double(rows.rows()) : kInf;
}
}  // namespace

Folds makeFolds(std::size_t n, int k, std::uint64_t seed) {
  if (k < 2) throw FitError("cross-validation needs at least 2 folds");
  if (n < 2) throw FitError("cross-validation needs at least 2 nodes");
  const std::size_t folds = std::min<std::size_t>(std::size_t(k), n);
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::uint64_t state = seed;
  for (std::size_t i = n - 1; i > 0; --i) std::swap(order[i], order[splitMix64(state) % (i + 1)]);
  Folds out(folds);
  for (std::size_t pos = 0; pos < n; ++pos) out[pos % folds].push_back(order[pos]);
  for (auto& f : out) std::sort(f.begin(), f.end());
  return out;
}

ErrorSummary summarizeErrors(const std::vector<double>& lengths) {
  std::vector<double> v;
  for (double x : lengths)
    if (std::isfinite(x)) v.push_back(x);
  ErrorSummary s;
  s.count = v.size();
  if (v.empty()) {
    s.mean = s.rms = s.p95 = s.max = kInf;
    return s;
  }
  std::sort(v.begin(), v.end());
  double sum = 0, sq = 0;
  for (double x : v) sum += x, sq += x * x;
  const double c = double(v.size());
  s.mean = sum / c;
  s.rms = std::sqrt(sq / c);
  s.max = v.back();
  double var = 0;
  for (double x : v) var += (x - s.mean) * (x - s.mean);
  s.se = v.size() > 1 ? std::sqrt(var / (c - 1) / c) : 0.0;
  const double pos = 0.95 * (c - 1);
  const std::size_t lo = std::size_t(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  s.p95 = v[lo] + (pos - double(lo)) * (v[hi] - v[lo]);
  return s;
}

namespace {
HeldOut finish(std::vector<double> errors) {
  HeldOut h;
  h.summary = summarizeErrors(errors);
  // A node that could not be predicted makes the procedure unusable, not better.
  if (std::any_of(errors.begin(), errors.end(), [](double e) { return !std::isfinite(e); }))
    h.summary.mean = kInf;
  h.errors = std::move(errors);
  return h;
}
// The training fit without fold S, from the full system's inverse: its errors at S,
// e_S = -B^-1 c_S; its coefficients at T, c' = c_T + Q_ST^T e_S; and the diagonal of its
// inverse at T (for its own leave-one-out, to choose the grid value without S),
// diag(M^-1)_T - diag(Q_ST^T B^-1 Q_ST). When the kernel block of s M^-1 is semidefinite
// (a tail that covers the kernel's order), s B is positive definite: Cholesky, and the
// diagonal as column norms of L^-1 Q_ST, a third of the LU solve's work. `score` is the
// mean of the training fit's leave-one-out errors at T. False when the reduced system is
// singular or a result is not finite. `inFold` is scratch of n entries.
bool scoreFold(const Eigen::MatrixXd& Minv, const Eigen::MatrixXd& C, const std::vector<std::size_t>& S, double sign,
               std::vector<char>& inFold, Eigen::MatrixXd& eS, double& score) {
  const std::size_t n = inFold.size();
  std::fill(inFold.begin(), inFold.end(), 0);
  for (std::size_t i : S) inFold[i] = 1;
  std::vector<long> Sidx(S.begin(), S.end()), Tidx;
  for (std::size_t i = 0; i < n; ++i)
    if (!inFold[i]) Tidx.push_back(long(i));
  const Eigen::MatrixXd B = Minv(Sidx, Sidx);
  const Eigen::MatrixXd CS = C(Sidx, Eigen::all);
  const Eigen::MatrixXd QST = Minv(Sidx, Tidx);
  Eigen::VectorXd quad;  // diag(Q_ST^T B^-1 Q_ST)
  const Eigen::LLT<Eigen::MatrixXd> llt(sign * B);
  if (llt.info() == Eigen::Success && llt.rcond() >= kSelectionMinRcond) {
    eS = -sign * llt.solve(CS);
    quad = sign * llt.matrixL().solve(QST).colwise().squaredNorm().transpose();
  } else {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(B);
    if (!lu.isInvertible() || !(lu.rcond() >= kSelectionMinRcond)) return false;
    eS = -lu.solve(CS);
    quad = QST.cwiseProduct(lu.solve(QST)).colwise().sum().transpose();
  }
  if (!eS.allFinite()) return false;
  const Eigen::MatrixXd cT = C(Tidx, Eigen::all) + QST.transpose() * eS;
  const Eigen::VectorXd diagT = Minv.diagonal()(Tidx) - quad;
  Eigen::MatrixXd eT(cT.rows(), 3);
  for (long r = 0; r < cT.rows(); ++r) eT.row(r) = cT.row(r) / diagT(r);
  score = meanLength(eT);
  return std::isfinite(score);
}
}  // namespace

TunedKFold tunedKFold(const FitProblem& problem, const std::vector<FitOptions>& grid, const Folds& folds,
                      Work* work, const std::string& label, int threads) {
  const std::size_t n = problem.size();
  const std::size_t G = grid.size(), K = folds.size();
  TunedKFold out;
  out.loocvMean.assign(G, kInf);
  out.loocvRms.assign(G, kInf);
  out.effectiveDof.assign(G, kNaN);
  std::vector<std::vector<double>> held(G, std::vector<double>(n, kNaN));
  std::vector<std::vector<double>> inner(G, std::vector<double>(K, kInf));
  std::vector<std::string> errorOf(G);  // why grid value g failed ("" when it did not)
  std::atomic<std::size_t> scored{0};
  // One grid value: writes only its own slots, so any order gives the serial result.
  auto scoreValue = [&](std::size_t g) {
    if (work) work->check();
    SystemInverse inv;
    try {
      inv = problem.invert(grid[g]);
    } catch (const FitError& e) {
      errorOf[g] = e.what();
      return;
    }
    if (!(inv.rcond >= kSelectionMinRcond)) {
      errorOf[g] = "the system is too ill-conditioned";
      return;
    }
    const Eigen::MatrixXd& Minv = inv.inverse;
    const Eigen::MatrixXd& C = inv.coefficients;
    // Leave-one-out over all nodes (Rippa): e_k = c_k / (M^-1)_kk.
    double sum = 0, sq = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double e = C.row(long(k)).norm() / std::abs(Minv(long(k), long(k)));
      sum += e;
      sq += e * e;
    }
    if (!std::isfinite(sum)) return;
    out.loocvMean[g] = sum / double(n);
    out.loocvRms[g] = std::sqrt(sq / double(n));
    out.effectiveDof[g] = double(n) - grid[g].kernel.definitenessSign() * grid[g].smoothing *
                                          Minv.topLeftCorner(long(n), long(n)).diagonal().sum();
    std::vector<char> inFold(n);
    for (std::size_t f = 0; f < K; ++f) {
      const std::vector<std::size_t>& S = folds[f];
      Eigen::MatrixXd eS;
      double score = 0;
      if (!scoreFold(Minv, C, S, grid[g].kernel.definitenessSign(), inFold, eS, score)) continue;
      inner[g][f] = score;
      for (std::size_t a = 0; a < S.size(); ++a) held[g][S[a]] = eS.row(long(a)).norm();
    }
  };
  parallelFor(G, threads, work, [&](std::size_t g) {
    scoreValue(g);
    const std::size_t k = ++scored;
    if (work) work->step(label + " " + std::to_string(k) + "/" + std::to_string(G));
  });
  for (const std::string& e : errorOf)
    if (!e.empty()) out.error = e;  // the last failure, as the serial loop kept it
  out.chosen = std::size_t(std::min_element(out.loocvMean.begin(), out.loocvMean.end()) - out.loocvMean.begin());
  if (G == 0 || !std::isfinite(out.loocvMean[out.chosen])) {
    if (out.error.empty()) out.error = "no parameter value gives a usable fit";
    out.heldOut = finish(std::vector<double>(n, kNaN));
    return out;
  }
  out.error.clear();
  std::vector<double> errors(n, kNaN);
  out.chosenPerFold.assign(K, G);
  for (std::size_t f = 0; f < K; ++f) {
    std::size_t best = G;
    for (std::size_t g = 0; g < G; ++g)
      if (std::isfinite(inner[g][f]) && (best == G || inner[g][f] < inner[best][f])) best = g;
    out.chosenPerFold[f] = best;
    if (best == G) continue;
    for (std::size_t i : folds[f]) errors[i] = held[best][i];
  }
  out.heldOut = finish(std::move(errors));
  return out;
}

HeldOut simpleKFold(const FitProblem& problem, ModelForm form, const Folds& folds) {
  const std::size_t n = problem.size();
  std::vector<double> errors(n, kNaN);
  std::vector<char> inFold(n);
  for (const auto& S : folds) {
    std::fill(inFold.begin(), inFold.end(), 0);
    for (std::size_t i : S) inFold[i] = 1;
    std::vector<std::size_t> T;
    for (std::size_t i = 0; i < n; ++i)
      if (!inFold[i]) T.push_back(i);
    try {
      const Model m = fitSimpleModel(problem, form, T);
      for (std::size_t i : S) {
        const Eigen::Vector3d& p = problem.measured()[i];
        errors[i] = (p + simpleDisplacement(m, p) - problem.truth()[i]).norm();
      }
    } catch (const FitError&) {
      // too few training nodes for this form: its held-out nodes stay unpredicted
    }
  }
  return finish(std::move(errors));
}

}  // namespace fieldcal
