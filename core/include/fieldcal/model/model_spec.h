/// \file
/// The one description of a model that the command line, the desktop app and the
/// calibration file share: every part of the model (its form, kernel with mu, target,
/// polynomial tail, R^2 and smoothing lambda), each with where its value came from: fixed
/// by the user, a default, or chosen, and by which criterion.
///
/// As a request (what recommendFit is asked for) only the user's parts carry values; the
/// rest are chosen. As a result (RecommendedFit::spec, Calibration::spec) every part has
/// its value and its origin. A calibration file records it and loading gives it back.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "fieldcal/fieldcal_export.h"
#include "fieldcal/model/kernel.h"
#include "fieldcal/model/model.h"

namespace fieldcal {

/// How R^2 (or lambda, for the polyharmonic kernels) was or is to be chosen.
enum class R2Method {
  Fixed,   ///< the value given
  Franke,  ///< Franke's rule R = 1.25 D / sqrt(N)
  Loocv,   ///< the smallest leave-one-out RMS error (Rippa)
  Tracks,  ///< the straightest corrected tracks (the paper's objective)
  Auto,    ///< the recommended fit: the whole model by K-fold cross-validation
};
/// "fixed", "franke", "loocv", "tracks" or "auto", as recorded in calibration files.
FIELDCAL_EXPORT const char* r2MethodName(R2Method m);
/// The method of a name written by r2MethodName, except "fixed" (a fixed R^2 is given as a
/// number); nullopt for anything else.
FIELDCAL_EXPORT std::optional<R2Method> parseR2Method(std::string_view s);

/// Who set a part of the model specification.
enum class PartOrigin {
  User,     ///< fixed by the user (a command-line option, the desktop app's controls)
  Default,  ///< not chosen by any criterion: the documented default of that part
  Chosen,   ///< chosen by the recommended fit; SpecPart::criterion says how
};
FIELDCAL_EXPORT const char* partOriginName(PartOrigin origin);  ///< "user", "default", "chosen"
/// The origin of a name written by partOriginName; nullopt for anything else.
FIELDCAL_EXPORT std::optional<PartOrigin> parsePartOrigin(std::string_view s);

/// One part of a model specification: its value and who set it.
template <class T>
struct SpecPart {
  T value{};                                ///< the part's value
  PartOrigin origin = PartOrigin::Default;  ///< who set it
  /// How a chosen part was chosen, e.g. "kfold_mean_error", "loocv_mean_error", "franke",
  /// "loocv_rms", "track_max_deviation", "do_no_harm", "planar_nodes"; "" otherwise.
  std::string criterion;

  /// Whether the user set it (the recommended fit then keeps it).
  bool fixed() const { return origin == PartOrigin::User; }
  /// Sets the value as the user's.
  void fix(T v) {
    value = std::move(v);
    origin = PartOrigin::User;
    criterion.clear();
  }
  /// Sets the value as chosen by the criterion `how`.
  void choose(T v, std::string how) {
    value = std::move(v);
    origin = PartOrigin::Chosen;
    criterion = std::move(how);
  }
  /// Same value, origin and criterion.
  bool operator==(const SpecPart& o) const {
    return value == o.value && origin == o.origin && criterion == o.criterion;
  }
};

/// How the candidates' cross-validated scores become one choice.
enum class SelectionRule {
  /// The smallest held-out mean error (ties: the simpler model).
  Minimum,
  /// Breiman's one-standard-error rule: the simplest candidate (none < rigid < affine <
  /// interpolants, these by effective degrees of freedom) whose held-out mean error is
  /// within one paired standard error of the smallest.
  OneStandardError,
};
FIELDCAL_EXPORT const char* selectionRuleName(SelectionRule rule);  ///< "minimum", "one_standard_error"
/// Accepts those names and the short forms "min" and "1se".
FIELDCAL_EXPORT std::optional<SelectionRule> parseSelectionRule(std::string_view text);

/// Every part of a model with its origin: what a fit was asked for, and, resolved, what it
/// became. The CLI and the desktop app build one from their options; the calibration file
/// records it.
struct FIELDCAL_EXPORT ModelSpec {
  SpecPart<ModelForm> form{ModelForm::Interpolant, PartOrigin::Default, {}};  ///< the form
  SpecPart<Kernel> kernel{Kernel::hmq(), PartOrigin::Default, {}};  ///< mu is Kernel::exponent
  SpecPart<Target> target{Target::Displacement, PartOrigin::Default, {}};  ///< what is fitted
  SpecPart<PolyTail> tail{PolyTail::Linear, PartOrigin::Default, {}};      ///< the tail
  /// The linear tail has only its in-plane terms (FitOptions::tailInPlane); its origin is
  /// the tail's. planeNormal: the plane's normal.
  bool tailInPlane = false;
  Eigen::Vector3d planeNormal = Eigen::Vector3d::Zero();  ///< when tailInPlane
  SpecPart<double> r2{0.0, PartOrigin::Default, {}};         ///< squared file units; 0 for kernels without R^2
  SpecPart<double> smoothing{0.0, PartOrigin::Default, {}};  ///< lambda >= 0

  /// How the parts that are not the user's are chosen. Auto is the recommended fit: the
  /// whole model by cross-validation (see recommended_fit.h). Franke, Loocv and Tracks
  /// choose only R^2, the other parts taking their defaults (hmq, displacement, linear).
  R2Method method = R2Method::Auto;
  SelectionRule rule = SelectionRule::Minimum;  ///< how scores become a choice
  int folds = 0;                  ///< K of the K-fold selection (0: kDefaultFoldCount)
  std::uint64_t foldSeed = 0;     ///< (0: kDefaultFoldSeed)

  /// The fit options of the (resolved) parts.
  FitOptions fitOptions() const;
  /// Whether any part of the model itself (form, kernel, target, tail) is the user's.
  bool fixesModelShape() const;
  /// Every part, origin and selection setting the same.
  bool operator==(const ModelSpec& o) const;
  /// Not operator==.
  bool operator!=(const ModelSpec& o) const { return !(*this == o); }
};

/// The recommended default request: every part chosen by the recommended fit.
FIELDCAL_EXPORT ModelSpec recommendedSpec();

/// The specification of a stored model whose choice is not recorded (a calibration made
/// without one, or a file written before specifications were): its parts, origin Default.
FIELDCAL_EXPORT ModelSpec specOfModel(const Model& model, R2Method method = R2Method::Fixed);

/// One line for people, e.g. "hmq on the displacement, linear tail, R^2 = 812 cm^2 (R/h =
/// 0.59, chosen by kfold_mean_error), no smoothing" or "no correction (do_no_harm)".
/// `units` names the length unit; `h` the node spacing for R/h (0: not shown).
FIELDCAL_EXPORT std::string describeSpec(const ModelSpec& spec, std::string_view units, double h = 0.0);

/// "kernel/target/poly" as recorded in calibration files and candidate tables (poly
/// "plane" for the linear tail in the plane); the simple forms are named by their form
/// ("none", "rigid", "affine").
FIELDCAL_EXPORT std::string modelName(const FitOptions& options);
/// The name of a resolved specification's model, as modelName(const FitOptions&).
FIELDCAL_EXPORT std::string modelName(const ModelSpec& spec);

/// JSON text of a spec (the "model_spec" object of a calibration file), and back. The
/// parser validates every field and throws InputError naming `source` and the field.
FIELDCAL_EXPORT std::string modelSpecToJson(const ModelSpec& spec);
/// The spec of JSON text written by modelSpecToJson (throws InputError).
FIELDCAL_EXPORT ModelSpec parseModelSpec(std::string_view json, const std::string& source);

}  // namespace fieldcal
