// The names of the length units (parseUnit, unitName and the lists in messages); not installed.
#pragma once

#include "fieldcal/base/enum_names.h"
#include "fieldcal/base/units.h"

namespace fieldcal {

// In the order the messages list them; "inch", "foot" and "feet" are aliases (parseUnit
// also ignores case and blanks).
inline constexpr NameTable<Unit> kUnitNames[] = {
    {Unit::Millimetre, "mm"}, {Unit::Centimetre, "cm"}, {Unit::Metre, "m"}, {Unit::Inch, "in"},
    {Unit::Foot, "ft"},       {Unit::Inch, "inch"},     {Unit::Foot, "foot"}, {Unit::Foot, "feet"}};

}  // namespace fieldcal
