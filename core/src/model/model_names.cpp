// The model's enum <-> name functions, each over its table in fieldcal/model/model_names.h.
#include "fieldcal/model/model_names.h"

namespace fieldcal {

const char* targetName(Target t) { return nameOf(kTargetNames, t, "displacement"); }
std::optional<Target> parseTarget(std::string_view s) { return parseName(kTargetNames, s); }

const char* polyName(PolyTail p) { return nameOf(kPolyTailNames, p); }
std::optional<PolyTail> parsePoly(std::string_view s) { return parseName(kPolyTailNames, s); }

const char* modelFormName(ModelForm f) { return nameOf(kModelFormNames, f); }
std::optional<ModelForm> parseModelForm(std::string_view s) { return parseName(kModelFormNames, s); }

const char* r2MethodName(R2Method m) { return nameOf(kR2MethodNames, m); }
std::optional<R2Method> parseR2Method(std::string_view s) {
  if (s == r2MethodName(R2Method::Fixed)) return std::nullopt;  // a fixed R^2 is a number
  return parseName(kR2MethodNames, s);
}

const char* partOriginName(PartOrigin o) { return nameOf(kPartOriginNames, o, "default"); }
std::optional<PartOrigin> parsePartOrigin(std::string_view s) { return parseName(kPartOriginNames, s); }

const char* selectionRuleName(SelectionRule rule) {
  return nameOf(kSelectionRuleNames, rule, "one_standard_error");
}
std::optional<SelectionRule> parseSelectionRule(std::string_view text) {
  return parseName(kSelectionRuleNames, text);
}

}  // namespace fieldcal
