/// \file
/// The types that describe a fitted mapping: what it fits (target, tail, kernel), the
/// options of a fit, and the Model every consumer evaluates (the corrector, the
/// calibration file, the tools). Fitting itself is in fit.h.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fieldcal/fieldcal_export.h"
#include "fieldcal/model/kernel.h"

namespace fieldcal {

/// What the interpolant is fitted to.
enum class Target {
  Position,      ///< fit f(P_i) = Q_i (the paper)
  Displacement,  ///< fit d(P_i) = Q_i - P_i and return p + d(p)
};
/// The polynomial tail added to the kernel sum (its degree; None: no tail).
enum class PolyTail { None = -1, Constant = 0, Linear = 1 };

/// What kind of mapping a model is. The interpolant is the method of the paper; the others
/// are the simpler models that the recommended fit falls back to when cross-validation
/// shows that the interpolant does not beat them (never making a site worse): no
/// correction, a rigid transform, an affine transform. They are stored as a Model with
/// zero kernel coefficients and the transform in the linear tail of the displacement, so
/// every consumer evaluates them with the same formula.
enum class ModelForm { Interpolant, None, Rigid, Affine };
FIELDCAL_EXPORT const char* modelFormName(ModelForm form);  ///< "interpolant", "none", "rigid", "affine"
/// The form of a name written by modelFormName; nullopt for anything else.
FIELDCAL_EXPORT std::optional<ModelForm> parseModelForm(std::string_view s);

/// "position" or "displacement", as in calibration files.
FIELDCAL_EXPORT const char* targetName(Target t);
/// The target of a name written by targetName; nullopt for anything else.
FIELDCAL_EXPORT std::optional<Target> parseTarget(std::string_view s);
/// "none", "constant" or "linear", as in calibration files and on the command line.
FIELDCAL_EXPORT const char* polyName(PolyTail p);
/// The tail of a name written by polyName; nullopt for anything else.
FIELDCAL_EXPORT std::optional<PolyTail> parsePoly(std::string_view s);
FIELDCAL_EXPORT int polyTermCount(PolyTail p);  ///< 0, 1 or 4 (the rows of Model::polyCoefficients in use)

/// The options of one fit: every part of the model but the data.
struct FitOptions {
  Kernel kernel = Kernel::hmq();  ///< the basis function phi
  double r2 = 100.0;  ///< shape parameter R^2, in squared file units
  Target target = Target::Displacement;  ///< what is interpolated
  PolyTail poly = PolyTail::Linear;      ///< the polynomial tail
  double smoothing = 0.0;  ///< lambda >= 0: solves (A + lambda I) instead of A
  /// A linear tail with only the two terms in the nodes' best-fitting plane (see
  /// FitProblem::planar): the displacement then does not change along the plane's normal.
  bool tailInPlane = false;
};

/// The orientation error field G(p) = R_true R_measured^T (docs/METHOD.md "Orientation"),
/// interpolated with the position fit's basis (same kernel, centres, R^2, tail, smoothing) in the chart
/// G = reference * exp(g): g are rotation vectors relative to the nodes' mean error, so the
/// chart's 180-degree cut is far from the data. Corrected orientation: G(p) * R_measured.
struct OrientationModel {
  Eigen::Quaterniond reference = Eigen::Quaterniond::Identity();  ///< the chart's origin
  std::vector<Eigen::Vector3d> coefficients;  ///< per centre
  /// Tail of the rotation-vector field, laid out as Model::polyCoefficients.
  Eigen::Matrix<double, 4, 3> polyCoefficients = Eigen::Matrix<double, 4, 3>::Zero();
};

/// One box of a local model (LocalModel): a small interpolant over the nodes near the box,
/// with the model's kernel, R^2, target, tail and smoothing.
struct LocalBox {
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();  ///< support's lower corner (weight 0 outside)
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();  ///< support's upper corner
  std::vector<std::uint32_t> nodes;  ///< its centres: indices into Model::centers, ascending
  std::vector<Eigen::Vector3d> coefficients;  ///< per centre, as Model::coefficients
  /// Tail, laid out as Model::polyCoefficients.
  Eigen::Matrix<double, 4, 3> polyCoefficients = Eigen::Matrix<double, 4, 3>::Zero();
  /// Orientation field in the chart of Model::orientation (empty without one).
  std::vector<Eigen::Vector3d> rotationCoefficients;
  /// Tail of the orientation field (zero without one).
  Eigen::Matrix<double, 4, 3> rotationPolyCoefficients = Eigen::Matrix<double, 4, 3>::Zero();
  /// The values of this box's interpolant at its centres at fit time (verified on load).
  std::vector<Eigen::Vector3d> nodeValues;
  /// The values of its orientation field (rotation vectors) at its centres at fit time.
  std::vector<Eigen::Vector3d> rotationNodeValues;
};

/// A partition-of-unity model (docs/METHOD.md "Past the dense limit"): overlapping boxes
/// on a uniform grid of cells, each with its own small interpolant, blended by
/// Shepard-normalised products of a C^2 bump (1 - s^2)^3 per axis. Box (i, j, k) covers
/// cell (i, j, k) widened by `overlap` cells on each side; a reading outside the grid is
/// weighted as the nearest point of the grid (the boundary boxes extrapolate).
struct LocalModel {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< lower corner of the grid
  Eigen::Vector3d cell = Eigen::Vector3d::Ones();    ///< cell size per axis (> 0)
  std::array<int, 3> dims = {1, 1, 1};               ///< cells per axis
  double overlap = 0.25;  ///< widening of each box beyond its cell, in cells (0 < overlap < 0.5)
  /// dims[0] * dims[1] * dims[2] boxes, box (i, j, k) at i + dims[0] * (j + dims[1] * k).
  std::vector<LocalBox> boxes;
};

/// Everything needed to evaluate the fitted mapping.
struct FIELDCAL_EXPORT Model {
  ModelForm form = ModelForm::Interpolant;  ///< the interpolant, or a simpler model
  Kernel kernel;                            ///< phi
  double r2 = 0.0;                          ///< shape parameter R^2 (squared file units)
  Target target = Target::Displacement;     ///< what was interpolated
  PolyTail poly = PolyTail::None;           ///< degree of the tail in use
  double smoothing = 0.0;                   ///< lambda of the fit (0: interpolates)
  std::vector<Eigen::Vector3d> centers;       ///< P_i
  std::vector<Eigen::Vector3d> coefficients;  ///< A_i
  /// Polynomial tail: row 0 constant, rows 1..3 the x, y, z terms; unused rows are zero.
  Eigen::Matrix<double, 4, 3> polyCoefficients = Eigen::Matrix<double, 4, 3>::Zero();

  /// Present when the snapshot had measured and true orientations.
  std::optional<OrientationModel> orientation;
  /// Present for a partition-of-unity model: then `coefficients` are zero and the boxes
  /// hold the kernel sums and tails (the model's own `polyCoefficients` are zero too, and
  /// with orientations its `orientation` gives only the chart's reference).
  std::optional<LocalModel> local;

  /// Straightforward scalar evaluation: the reference the fast Corrector is tested against.
  Eigen::Vector3d evaluate(const Eigen::Vector3d& p) const;
  /// The orientation correction G(p) (identity without an orientation model).
  Eigen::Quaterniond evaluateRotation(const Eigen::Vector3d& p) const;
};

/// How well the solved system holds: residuals at the nodes and its conditioning.
struct FitDiagnostics {
  double maxNodeResidual = 0.0;  ///< max |f(P_i) - y_i| of the solved system (file units)
  double rmsNodeResidual = 0.0;  ///< RMS of the same
  double rcond = 0.0;  ///< reciprocal condition number estimate (1-norm) of the system
};

/// A fitted model with its diagnostics.
struct FitResult {
  Model model;                 ///< the mapping
  FitDiagnostics diagnostics;  ///< of the system it was solved from
};

}  // namespace fieldcal
