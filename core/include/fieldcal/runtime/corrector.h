/// \file
/// The runtime corrector: evaluates a fitted Model on tracker readings. Immutable after
/// construction, so one instance may be shared by any number of threads; correcting a
/// reading allocates nothing. Centres and coefficients are held as structure-of-arrays,
/// padded to a multiple of 8, so the direct sum vectorises.
#pragma once

#include <cstddef>
#include <memory>

#include <Eigen/Core>

#include "fieldcal/fieldcal_export.h"
#include "fieldcal/model/model.h"

namespace fieldcal {

/// Instruction sets the direct sum is compiled for. Auto picks the best the running CPU
/// supports (checked once at construction), so one binary runs at full speed on AVX2 and
/// AVX-512 machines; the explicit levels exist so tests and benchmarks can pin a path.
enum class SimdLevel { Auto, Baseline, Avx2, Avx512 };
/// "auto", "baseline", "avx2" or "avx512".
FIELDCAL_EXPORT const char* simdLevelName(SimdLevel level);

/// Corrects readings with one model. Thread-safe: every member is const after
/// construction.
class FIELDCAL_EXPORT Corrector {
 public:
  /// Prepares `model` for evaluation (copies what it needs; `model` may go away).
  /// Throws FitError when `level` is not supported here.
  explicit Corrector(const Model& model, SimdLevel level = SimdLevel::Auto);
  /// Whether this build and CPU can run `level` (Baseline and Auto always can).
  static bool supports(SimdLevel level);
  /// The level actually used (never Auto).
  SimdLevel simdLevel() const noexcept;
  ~Corrector();
  Corrector(const Corrector&) = delete;
  Corrector& operator=(const Corrector&) = delete;
  /// Moves; the moved-from corrector may only be destroyed or assigned to.
  Corrector(Corrector&&) noexcept;
  /// Moves; the moved-from corrector may only be destroyed or assigned to.
  Corrector& operator=(Corrector&&) noexcept;

  /// Corrects one reading: out = f(in). `in` and `out` may alias.
  void correct(const double in[3], double out[3]) const noexcept;
  /// The corrected position of the reading `in`.
  Eigen::Vector3d correct(const Eigen::Vector3d& in) const noexcept;
  /// Corrects a pose: position as correct(), orientation (unit quaternion w,x,y,z,
  /// Hamilton, sensor -> tracker) as G(p) * q. Without an orientation model the
  /// orientation is copied through. The arrays may alias.
  void correctPose(const double inPos[3], const double inQuat[4], double outPos[3],
                   double outQuat[4]) const noexcept;
  /// Whether the model also corrects orientations.
  bool hasOrientation() const noexcept;

  /// Corrects n readings stored as x,y,z triples; `threads` = 0 uses all cores.
  void correctBatch(const double* in, double* out, std::size_t n, unsigned threads = 1) const;

  /// Number of centres (nodes) of the model.
  std::size_t centerCount() const noexcept;
  /// The model as it was given.
  const Model& model() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fieldcal
