/// \file
/// Length units of snapshot, track and calibration files.
#pragma once

#include <optional>
#include <string_view>

#include "fieldcal/fieldcal_export.h"

namespace fieldcal {

/// A length unit. Files name it in their header (`# units: cm`); a calibration applies to
/// readings in the unit of the snapshot it was fitted to.
enum class Unit { Millimetre, Centimetre, Metre, Inch, Foot };

/// Parses "mm", "cm", "m", "in", "ft" (case-insensitive, surrounding blanks ignored).
FIELDCAL_EXPORT std::optional<Unit> parseUnit(std::string_view text);
/// The short name used in files: "mm", "cm", "m", "in", "ft".
FIELDCAL_EXPORT const char* unitName(Unit unit);
/// Size of one unit in metres (exact for the SI units and the international inch/foot).
FIELDCAL_EXPORT double unitInMetres(Unit unit);
/// Factor that converts a length from `from` to `to`.
FIELDCAL_EXPORT double unitFactor(Unit from, Unit to);

}  // namespace fieldcal
