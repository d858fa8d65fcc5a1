#include "fieldcal/base/units.h"

#include <cctype>
#include <string>

#include "fieldcal/base/unit_names.h"

namespace fieldcal {

std::optional<Unit> parseUnit(std::string_view text) {
  std::string s;
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c)))
      s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return parseName(kUnitNames, s);
}

const char* unitName(Unit unit) { return nameOf(kUnitNames, unit, "cm"); }

double unitInMetres(Unit unit) {
  switch (unit) {
    case Unit::Millimetre: return 0.001;
    case Unit::Centimetre: return 0.01;
    case Unit::Metre: return 1.0;
    case Unit::Inch: return 0.0254;
    case Unit::Foot: return 0.3048;
  }
  return 0.01;
}

double unitFactor(Unit from, Unit to) {
  return from == to ? 1.0 : unitInMetres(from) / unitInMetres(to);
}

}  // namespace fieldcal
