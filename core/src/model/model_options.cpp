#include "fieldcal/model/model_options.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "fieldcal/base/io_util.h"
#include "fieldcal/model/model_names.h"

namespace fieldcal {

namespace {

// A refused option; applyModelOptions turns it into its returned message.
struct Refusal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using Text = std::optional<std::string>;

// The value as a finite number (the CLI's numberOption wording).
std::optional<double> number(const char* name, const Text& value) {
  if (!value) return std::nullopt;
  double d = 0;
  if (!parseDouble(*value, d)) throw Refusal(std::string("--") + name + " needs a finite number, got '" + *value + "'");
  return d;
}

// The value as an integer (the CLI's integerOption wording).
std::optional<long> integer(const char* name, const Text& value) {
  if (!value) return std::nullopt;
  long d = 0;
  if (!parseInt(*value, d)) throw Refusal(std::string("--") + name + " needs an integer, got '" + *value + "'");
  return d;
}

bool isSimple(ModelForm form) { return form != ModelForm::Interpolant; }

// R^2 and lambda back to their defaults: they are in a kernel's units.
void freeKernelUnits(ModelSpec& s) {
  const ModelSpec d = recommendedSpec();
  s.r2 = d.r2;
  s.smoothing = d.smoothing;
}

// --kernel, --mu. A kernel the user had not fixed as this one: its R^2 and lambda were
// for another kernel (or one that was chosen), so they are freed.
void applyKernel(const ModelOptions& o, ModelSpec& s) {
  const std::optional<double> mu = number("mu", o.mu);
  if (!o.kernel && !mu) return;
  const std::string name = o.kernel.value_or("mq");
  const std::optional<Kernel> kernel = Kernel::parse(name, mu);
  if (!kernel)
    throw Refusal("invalid --kernel '" + name + "'" +
                  (mu ? " with --mu " + formatDouble(*mu) + " (hmq is mu=0.5, rmq mu=-0.5; integer mu >= 0 is not allowed)"
                      : " (expected hmq, rmq, mq with --mu, r or r3)"));
  if (!(s.kernel.fixed() && s.kernel.value == *kernel)) freeKernelUnits(s);
  s.kernel.fix(*kernel);
}

// --model. A simple form has no kernel, target, tail, R^2 or lambda: they are freed.
void applyForm(const ModelOptions& o, ModelSpec& s) {
  if (!o.model) return;
  const ModelSpec d = recommendedSpec();
  if (*o.model == "auto") {
    s.form = d.form;
    return;
  }
  const std::optional<ModelForm> form = parseModelForm(*o.model);
  if (!form) throw Refusal("invalid --model '" + *o.model + "' (expected auto, " + namesList(kModelFormNames, ", ", " or ") + ")");
  s.form.fix(*form);
  if (!isSimple(*form)) return;
  s.kernel = d.kernel;
  s.target = d.target;
  s.tail = d.tail;
  s.tailInPlane = d.tailInPlane;
  freeKernelUnits(s);
}

void applyTarget(const ModelOptions& o, ModelSpec& s) {
  if (!o.target) return;
  const std::optional<Target> t = parseTarget(*o.target);
  if (!t) throw Refusal("invalid --target '" + *o.target + "' (expected " + namesList(kTargetNames, ", ", " or ") + ")");
  s.target.fix(*t);
}

// --poly; "plane" is the linear tail in the plane of planar nodes.
void applyTail(const ModelOptions& o, ModelSpec& s) {
  if (!o.poly) return;
  const bool plane = *o.poly == "plane";
  const std::optional<PolyTail> p = plane ? std::optional<PolyTail>(PolyTail::Linear) : parsePoly(*o.poly);
  if (!p) throw Refusal("invalid --poly '" + *o.poly + "' (expected " + namesList(kPolyTailNames, ", ") + " or plane)");
  s.tail.fix(*p);
  s.tailInPlane = plane;
}

void applySmoothing(const ModelOptions& o, ModelSpec& s) {
  const std::optional<double> l = number("smoothing", o.smoothing);
  if (!l) return;
  if (*l < 0) throw Refusal("--smoothing must be >= 0");
  s.smoothing.fix(*l);
}

// --selection-rule, --folds, --fold-seed: how a cross-validated choice is made.
void applySelection(const ModelOptions& o, ModelSpec& s) {
  if (o.rule) {
    const std::optional<SelectionRule> r = parseSelectionRule(*o.rule);
    if (!r) throw Refusal("invalid --selection-rule '" + *o.rule + "' (expected minimum or 1se)");
    s.rule = *r;
  }
  if (const std::optional<long> k = integer("folds", o.folds)) {
    if (*k < 2 || *k > 1000) throw Refusal("--folds must be from 2 to 1000");
    s.folds = int(*k);
  }
  if (const Text& v = o.foldSeed) {
    std::uint64_t seed = 0;
    if (v->empty() || v->size() > 19 || v->find_first_not_of("0123456789") != std::string::npos ||
        (seed = std::stoull(*v)) == 0)
      throw Refusal("--fold-seed must be a positive integer");
    s.foldSeed = seed;
  }
}

// --r2: a method (R^2 freed, to be chosen by it) or a fixed value. Without it, naming any
// part chooses the rest again, as `fieldcal-cli fit` does with no --r2.
void applyR2(const ModelOptions& o, ModelSpec& s) {
  if (!o.r2) {
    s.method = R2Method::Auto;
    return;
  }
  if (const std::optional<R2Method> m = parseR2Method(*o.r2)) {
    s.method = *m;
    s.r2 = recommendedSpec().r2;
    return;
  }
  double v = 0;
  if (!parseDouble(*o.r2, v) || !(v > 0) || !std::isfinite(v))
    throw Refusal("invalid --r2 '" + *o.r2 + "' (a positive number, auto, franke, loocv or tracks)");
  s.method = R2Method::Fixed;
  s.r2.fix(v);
}

// A part of an interpolant named without --model: a simple form the user had fixed gives
// way to the chosen form.
void allowInterpolant(const ModelOptions& o, ModelSpec& s) {
  const bool namesInterpolantPart = o.kernel || o.mu || o.target || o.poly || o.smoothing || (o.r2 && *o.r2 != "auto");
  if (!o.model && namesInterpolantPart && s.form.fixed() && isSimple(s.form.value)) s.form = recommendedSpec().form;
}

// Method auto chooses every part that is not the user's: those go back to their defaults.
void freeUnfixed(ModelSpec& s) {
  if (s.method == R2Method::Auto) resetUnfixedParts(s);
}

// A simple form named with a part it does not have (lambda is not refused: the CLI never
// did). A simple form the user fixed earlier instead gives way (allowInterpolant), except
// to --r2 auto, which chooses around it.
void refuseSimpleFormParts(const ModelOptions& o, const ModelSpec& s) {
  if (o.model && isSimple(s.form.value) && (o.kernel || o.mu || o.target || o.poly || o.r2))
    throw Refusal(std::string("--model ") + modelFormName(s.form.value) + " has no kernel, target, tail or R^2 to set");
}

}  // namespace

void resetUnfixedParts(ModelSpec& s) {
  const ModelSpec d = recommendedSpec();
  if (!s.form.fixed()) s.form = d.form;
  if (!s.kernel.fixed()) s.kernel = d.kernel;
  if (!s.target.fixed()) s.target = d.target;
  if (!s.tail.fixed()) {
    s.tail = d.tail;
    s.tailInPlane = d.tailInPlane;
  }
  s.planeNormal = d.planeNormal;  // resolved by the fit from the nodes
  if (!s.r2.fixed()) s.r2 = d.r2;
  if (!s.smoothing.fixed()) s.smoothing = d.smoothing;
}

bool ModelOptions::any() const {
  return model || kernel || mu || r2 || target || poly || smoothing || rule || folds || foldSeed;
}

std::string applyModelOptions(const ModelOptions& o, ModelSpec& spec) {
  if (!o.any()) return "";
  ModelSpec s = spec;
  try {
    // The order of `fieldcal-cli fit`'s checks: the first bad option is the one named.
    allowInterpolant(o, s);
    applyKernel(o, s);
    applyForm(o, s);
    applyTarget(o, s);
    applyTail(o, s);
    applySmoothing(o, s);
    applySelection(o, s);
    applyR2(o, s);
    freeUnfixed(s);
    refuseSimpleFormParts(o, s);
  } catch (const Refusal& e) {
    return e.what();
  }
  spec = s;
  return "";
}

}  // namespace fieldcal
