// The local (partition-of-unity) section of a calibration file (docs/FORMATS.md "Local
// model"): shared by the writer (calibration.cpp) and the reader (calibration_reader.cpp).
#pragma once

#include <cstddef>

#include <nlohmann/json.hpp>

#include "fieldcal/model/model.h"

namespace fieldcal::detail {

// The diagonal of the centres' bounding box (at least 1): the scale of the tolerances,
// from the centres themselves, never from a figure the file states.
double centresExtent(const Model& model);
// The rounding allowed when box `b`'s interpolant is re-evaluated at its centres: 1e-9 of
// `extent` plus 1e-11 of its largest sum of term magnitudes, and never more than 1e-6 of
// `extent` whatever the coefficients.
double localBoxTolerance(const Model& model, std::size_t b, double extent);
// The "local" section of a model with `local` set.
nlohmann::json localModelJson(const Model& model);

}  // namespace fieldcal::detail
