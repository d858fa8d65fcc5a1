#include "fieldcal/model/model_spec.h"

#include <cmath>
#include <cstdio>

#include "fieldcal/base/errors.h"
#include "fieldcal/base/io_util.h"
#include "fieldcal/model/model_names.h"
#include "model/model_spec_json.h"

namespace fieldcal {

FitOptions ModelSpec::fitOptions() const {
  FitOptions o;
  o.kernel = kernel.value;
  o.target = target.value;
  o.poly = tail.value;
  o.r2 = r2.value;
  o.smoothing = smoothing.value;
  o.tailInPlane = tailInPlane && tail.value == PolyTail::Linear;
  return o;
}

bool ModelSpec::fixesModelShape() const {
  return form.fixed() || kernel.fixed() || target.fixed() || tail.fixed();
}

bool ModelSpec::operator==(const ModelSpec& o) const {
  return form == o.form && kernel == o.kernel && target == o.target && tail == o.tail &&
         tailInPlane == o.tailInPlane && planeNormal == o.planeNormal && r2 == o.r2 &&
         smoothing == o.smoothing && method == o.method && rule == o.rule && folds == o.folds &&
         foldSeed == o.foldSeed;
}

ModelSpec recommendedSpec() { return ModelSpec{}; }

ModelSpec specOfModel(const Model& m, R2Method method) {
  ModelSpec s;
  s.form = {m.form, PartOrigin::Default, ""};
  s.kernel = {m.kernel, PartOrigin::Default, ""};
  s.target = {m.target, PartOrigin::Default, ""};
  s.tail = {m.poly, PartOrigin::Default, ""};
  s.r2 = {m.r2, PartOrigin::Default, ""};
  s.smoothing = {m.smoothing, PartOrigin::Default, ""};
  s.method = method;
  return s;
}

std::string modelName(const FitOptions& o) {
  const bool plane = o.poly == PolyTail::Linear && o.tailInPlane;
  return o.kernel.name() + "/" + targetName(o.target) + "/" + (plane ? "plane" : polyName(o.poly));
}

std::string modelName(const ModelSpec& s) {
  if (s.form.value != ModelForm::Interpolant) return modelFormName(s.form.value);
  return modelName(s.fitOptions());
}

namespace {
std::string how(const SpecPart<double>& p) {
  switch (p.origin) {
    case PartOrigin::User: return "given";
    case PartOrigin::Default: return "default";
    case PartOrigin::Chosen: return "chosen by " + p.criterion;
  }
  return "";
}
std::string g4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

std::string describeSpec(const ModelSpec& s, std::string_view units, double h) {
  const std::string u(units);
  switch (s.form.value) {
    case ModelForm::None: return "no correction";
    case ModelForm::Rigid: return "a rigid transform (rotation and translation)";
    case ModelForm::Affine:
      return std::string("an affine transform") + (s.tailInPlane ? " in the nodes' plane" : "");
    case ModelForm::Interpolant: break;
  }
  std::string out = s.kernel.value.name();
  if (s.kernel.value.name() == "mq") out += " (mu " + g4(s.kernel.value.exponent) + ")";
  out += std::string(" on the ") + (s.target.value == Target::Position ? "true points" : "displacement");
  out += std::string(", ") + polyName(s.tail.value) + " tail" +
         (s.tailInPlane && s.tail.value == PolyTail::Linear ? " in the nodes' plane" : "");
  if (s.kernel.value.usesR2()) {
    out += ", R^2 = " + g4(s.r2.value) + " " + u + "^2";
    if (h > 0) out += " (R/h = " + g4(std::sqrt(s.r2.value) / h) + ")";
    out += " " + how(s.r2);
  }
  if (s.smoothing.value > 0) out += ", smoothing " + g4(s.smoothing.value) + " (" + how(s.smoothing) + ")";
  else out += ", no smoothing";
  return out;
}

namespace detail {

using nlohmann::json;

namespace {
json part(const char* value, PartOrigin origin, const std::string& criterion) {
  return {{"value", value}, {"origin", partOriginName(origin)}, {"criterion", criterion}};
}
template <class T>
json part(const SpecPart<T>& p, json value) {
  return {{"value", std::move(value)}, {"origin", partOriginName(p.origin)}, {"criterion", p.criterion}};
}
}  // namespace

json modelSpecJson(const ModelSpec& s) {
  json kernel = part(s.kernel, s.kernel.value.name());
  kernel["mu"] = s.kernel.value.exponent;
  json tail = part(s.tail, polyName(s.tail.value));
  tail["in_plane"] = s.tailInPlane;
  tail["plane_normal"] = json::array({s.planeNormal.x(), s.planeNormal.y(), s.planeNormal.z()});
  return {{"form", part(modelFormName(s.form.value), s.form.origin, s.form.criterion)},
          {"kernel", kernel},
          {"target", part(s.target, targetName(s.target.value))},
          {"tail", tail},
          {"r2", part(s.r2, s.r2.value)},
          {"smoothing", part(s.smoothing, s.smoothing.value)},
          {"method", r2MethodName(s.method)},
          {"rule", selectionRuleName(s.rule)},
          {"folds", s.folds},
          {"fold_seed", s.foldSeed}};
}

namespace {
class SpecReader {
 public:
  SpecReader(const json& root, const std::string& source) : root_(root), source_(source) {}
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(source_, 0, 0, "'model_spec." + field + "' " + what);
  }
  const json& member(const json& obj, const std::string& key, const std::string& field) const {
    if (!obj.is_object()) fail(field, "must be an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(field.empty() ? key : field + "." + key, "is missing");
    return *it;
  }
  std::string text(const json& obj, const std::string& key, const std::string& field) const {
    const json& v = member(obj, key, field);
    if (!v.is_string()) fail(field + "." + key, "must be a string");
    return v.get<std::string>();
  }
  double number(const json& obj, const std::string& key, const std::string& field) const {
    const json& v = member(obj, key, field);
    if (!v.is_number()) fail(field + "." + key, "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field + "." + key, "must be finite");
    return d;
  }
  template <class T>
  void origin(const json& obj, const std::string& field, SpecPart<T>& p) const {
    auto o = parsePartOrigin(text(obj, "origin", field));
    if (!o) fail(field + ".origin", "must be " + namesList(kPartOriginNames, ", ", " or "));
    p.origin = *o;
    p.criterion = text(obj, "criterion", field);
    if (p.criterion.size() > 64) fail(field + ".criterion", "is too long");
  }
  const json& root() const { return root_; }
  // A part whose value is a name: `parse` turns it into the value, or nullopt.
  template <class T, class Parse>
  const json& namedPart(const json& root, const std::string& field, Parse&& parse, const std::string& expected,
                        SpecPart<T>& part) const {
    const json& p = member(root, field, "");
    auto v = parse(text(p, "value", field));
    if (!v) fail(field + ".value", "must be " + expected);
    part.value = *v;
    origin(p, field, part);
    return p;
  }

 private:
  const json& root_;
  const std::string& source_;
};
}  // namespace

ModelSpec modelSpecFromJson(const json& j, const std::string& source) {
  SpecReader rd(j, source);
  if (!j.is_object()) rd.fail("", "must be an object");
  ModelSpec s;
  rd.namedPart(j, "form", parseModelForm, namesList(kModelFormNames, ", ", " or "), s.form);
  {
    const json& p = rd.member(j, "kernel", "");
    const std::string name = rd.text(p, "value", "kernel");
    const double mu = rd.number(p, "mu", "kernel");
    auto k = name == "r" || name == "r3" ? Kernel::parse(name) : Kernel::parse(name, mu);
    if (!k || k->exponent != mu) rd.fail("kernel", "names an unknown kernel or a mu that does not fit it");
    s.kernel.value = *k;
    rd.origin(p, "kernel", s.kernel);
  }
  rd.namedPart(j, "target", parseTarget, namesList(kTargetNames, ", ", " or "), s.target);
  {
    const json& p = rd.namedPart(j, "tail", parsePoly, namesList(kPolyTailNames, ", ", " or "), s.tail);
    const json& inPlane = rd.member(p, "in_plane", "tail");
    if (!inPlane.is_boolean()) rd.fail("tail.in_plane", "must be true or false");
    s.tailInPlane = inPlane.get<bool>();
    const json& n = rd.member(p, "plane_normal", "tail");
    if (!n.is_array() || n.size() != 3) rd.fail("tail.plane_normal", "must be an array of 3 numbers");
    for (std::size_t k = 0; k < 3; ++k) {
      if (!n[k].is_number() || !std::isfinite(n[k].get<double>()))
        rd.fail("tail.plane_normal", "must hold finite numbers");
      s.planeNormal[long(k)] = n[k].get<double>();
    }
  }
  {
    const json& p = rd.member(j, "r2", "");
    s.r2.value = rd.number(p, "value", "r2");
    if (s.r2.value < 0) rd.fail("r2.value", "must be >= 0");
    rd.origin(p, "r2", s.r2);
  }
  {
    const json& p = rd.member(j, "smoothing", "");
    s.smoothing.value = rd.number(p, "value", "smoothing");
    if (s.smoothing.value < 0) rd.fail("smoothing.value", "must be >= 0");
    rd.origin(p, "smoothing", s.smoothing);
  }
  const std::string method = rd.text(j, "method", "");
  if (method == "fixed") s.method = R2Method::Fixed;
  else if (auto m = parseR2Method(method)) s.method = *m;
  else rd.fail("method", "must be auto, franke, loocv, tracks or fixed");
  auto rule = parseSelectionRule(rd.text(j, "rule", ""));
  if (!rule) rd.fail("rule", "must be " + namesList(kSelectionRuleNames, ", ", " or "));
  s.rule = *rule;
  const json& folds = rd.member(j, "folds", "");
  if (!folds.is_number_integer() || folds.get<long long>() < 0 || folds.get<long long>() > 1000000)
    rd.fail("folds", "must be an integer from 0 to 1000000");
  s.folds = int(folds.get<long long>());
  const json& seed = rd.member(j, "fold_seed", "");
  if (!seed.is_number_unsigned()) rd.fail("fold_seed", "must be a non-negative integer");
  s.foldSeed = seed.get<std::uint64_t>();
  return s;
}

}  // namespace detail

std::string modelSpecToJson(const ModelSpec& spec) { return detail::modelSpecJson(spec).dump(1) + "\n"; }

ModelSpec parseModelSpec(std::string_view text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, 0, std::string("invalid JSON in a model specification: ") + e.what());
  }
  return detail::modelSpecFromJson(j, source);
}

}  // namespace fieldcal
