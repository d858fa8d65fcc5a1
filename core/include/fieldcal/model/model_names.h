// The names of the model's enums as files and options spell them: one table each, behind
// targetName/parseTarget, polyName/parsePoly, modelFormName/parseModelForm, r2MethodName/
// parseR2Method, partOriginName/parsePartOrigin, selectionRuleName/parseSelectionRule and
// the lists of names in messages (not installed).
#pragma once

#include "fieldcal/base/enum_names.h"
#include "fieldcal/model/model.h"
#include "fieldcal/model/model_spec.h"

namespace fieldcal {

inline constexpr NameTable<Target> kTargetNames[] = {{Target::Position, "position"},
                                                     {Target::Displacement, "displacement"}};
inline constexpr NameTable<PolyTail> kPolyTailNames[] = {
    {PolyTail::None, "none"}, {PolyTail::Constant, "constant"}, {PolyTail::Linear, "linear"}};
inline constexpr NameTable<ModelForm> kModelFormNames[] = {{ModelForm::Interpolant, "interpolant"},
                                                           {ModelForm::None, "none"},
                                                           {ModelForm::Rigid, "rigid"},
                                                           {ModelForm::Affine, "affine"}};
// parseR2Method refuses "fixed" (a fixed R^2 is given as a number).
inline constexpr NameTable<R2Method> kR2MethodNames[] = {{R2Method::Fixed, "fixed"},
                                                         {R2Method::Franke, "franke"},
                                                         {R2Method::Loocv, "loocv"},
                                                         {R2Method::Tracks, "tracks"},
                                                         {R2Method::Auto, "auto"}};
inline constexpr NameTable<PartOrigin> kPartOriginNames[] = {
    {PartOrigin::User, "user"}, {PartOrigin::Default, "default"}, {PartOrigin::Chosen, "chosen"}};
// "min" and "1se" are the command line's short aliases.
inline constexpr NameTable<SelectionRule> kSelectionRuleNames[] = {{SelectionRule::Minimum, "minimum"},
                                                                   {SelectionRule::OneStandardError, "one_standard_error"},
                                                                   {SelectionRule::Minimum, "min"},
                                                                   {SelectionRule::OneStandardError, "1se"}};

}  // namespace fieldcal
