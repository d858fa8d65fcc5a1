/// \file
/// Radial basis functions phi(r) of the interpolant f(p) = sum_i A_i phi(|p - P_i|) + poly(p).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "fieldcal/fieldcal_export.h"

namespace fieldcal {

/// The two kernel families: multiquadrics (with the shape parameter R^2) and polyharmonic
/// splines (scale-free).
enum class KernelFamily {
  /// phi(r) = (r^2 + R^2)^mu. mu = +1/2 is Hardy's multiquadric (HMQ); mu = -1/2 the
  /// reciprocal multiquadric (RMQ). The paper printed HMQ's omega_i as the reciprocal by
  /// mistake: HMQ has exponent +1/2.
  Multiquadric,
  /// phi(r) = r^k, k odd (1: linear, 3: cubic). Conditionally positive definite of order
  /// (k+1)/2, so r^3 needs at least the linear tail. R^2 is not used.
  Polyharmonic,
};

/// A kernel phi: its family and exponent. Compare with ==; name() and parse() convert to
/// and from the names used in files and on the command line.
struct FIELDCAL_EXPORT Kernel {
  KernelFamily family = KernelFamily::Multiquadric;  ///< multiquadric or polyharmonic
  double exponent = 0.5;  ///< mu for the multiquadric family, k for polyharmonic

  /// Hardy's multiquadric, mu = +1/2 (the paper's kernel).
  static Kernel hmq() { return {KernelFamily::Multiquadric, 0.5}; }
  /// The reciprocal multiquadric, mu = -1/2.
  static Kernel rmq() { return {KernelFamily::Multiquadric, -0.5}; }
  /// The polyharmonic spline r^k (k = 1 or 3).
  static Kernel polyharmonic(int k) { return {KernelFamily::Polyharmonic, double(k)}; }

  /// "hmq", "rmq", "mq" (general mu), "r" or "r3".
  std::string name() const;
  /// Parses a name as above; `mu` applies to "mq" (and must equal +-1/2 for hmq/rmq if given).
  static std::optional<Kernel> parse(std::string_view name, std::optional<double> mu = {});
  /// Whether the shape parameter R^2 affects this kernel.
  bool usesR2() const { return family == KernelFamily::Multiquadric; }
  /// phi as a function of the squared distance d2 = |p - P_i|^2.
  double operator()(double d2, double r2) const;
  /// Minimum polynomial tail degree for a well-posed system (-1: none needed).
  int minimumPolyDegree() const;
  /// The sign s for which s * phi is conditionally positive definite: -1 for HMQ (and mq
  /// with 0 < mu < 1) and r, +1 for RMQ and r^3. Smoothing adds s * lambda to the
  /// diagonal; with the other sign a large lambda would drive the matrix through
  /// singularity instead of towards the least-squares polynomial.
  int definitenessSign() const;

  /// Same family and exponent.
  bool operator==(const Kernel& o) const { return family == o.family && exponent == o.exponent; }
  /// Not the same family and exponent.
  bool operator!=(const Kernel& o) const { return !(*this == o); }
};

}  // namespace fieldcal
