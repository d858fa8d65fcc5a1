#include "fieldcal/model/kernel.h"

#include <cmath>

namespace fieldcal {

std::string Kernel::name() const {
  if (family == KernelFamily::Polyharmonic) return exponent == 1.0 ? "r" : "r3";
  if (exponent == 0.5) return "hmq";
  if (exponent == -0.5) return "rmq";
  return "mq";
}

std::optional<Kernel> Kernel::parse(std::string_view name, std::optional<double> mu) {
  if (mu && !std::isfinite(*mu)) return std::nullopt;
  if (name == "hmq") {
    if (mu && *mu != 0.5) return std::nullopt;
    return hmq();
  }
  if (name == "rmq") {
    if (mu && *mu != -0.5) return std::nullopt;
    return rmq();
  }
  if (name == "mq") {
    if (!mu) return std::nullopt;
    // Integer mu >= 0 makes phi a polynomial: the system is singular for large N.
    if (*mu >= 0 && std::floor(*mu) == *mu) return std::nullopt;
    return Kernel{KernelFamily::Multiquadric, *mu};
  }
  if (mu) return std::nullopt;
  if (name == "r" || name == "r1") return polyharmonic(1);
  if (name == "r3") return polyharmonic(3);
  return std::nullopt;
}

double Kernel::operator()(double d2, double r2) const {
  if (family == KernelFamily::Polyharmonic) {
    double r = std::sqrt(d2);
    return exponent == 1.0 ? r : d2 * r;
  }
  double s = d2 + r2;
  if (exponent == 0.5) return std::sqrt(s);
  if (exponent == -0.5) return 1.0 / std::sqrt(s);
  return std::pow(s, exponent);
}

int Kernel::minimumPolyDegree() const {
  if (family == KernelFamily::Polyharmonic) return exponent == 1.0 ? -1 : 1;
  // (r^2+R^2)^mu is conditionally positive definite of order ceil(mu) for mu > 0 (and
  // positive definite for mu < 0). For 0 < mu < 1 the matrix is nonsingular without any
  // tail (Micchelli 1986), so the paper's HMQ needs none.
  if (exponent < 1.0) return -1;
  return int(std::ceil(exponent)) - 1;
}

int Kernel::definitenessSign() const {
  // (-1)^ceil(mu) for the multiquadric family with mu > 0 (Micchelli 1986), +1 for the
  // positive definite mu < 0; r^k, k odd, is conditionally positive definite with the
  // sign (-1)^((k+1)/2).
  if (family == KernelFamily::Polyharmonic) return (int(exponent) + 1) / 2 % 2 == 0 ? 1 : -1;
  if (exponent < 0) return 1;
  return int(std::ceil(exponent)) % 2 == 0 ? 1 : -1;
}

}  // namespace fieldcal
