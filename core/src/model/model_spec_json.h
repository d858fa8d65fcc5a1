// Internal: the model specification as a JSON value, for the calibration file.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

#include "fieldcal/model/model_spec.h"

namespace fieldcal::detail {

nlohmann::json modelSpecJson(const ModelSpec& spec);
// Throws InputError naming `source` and the offending field ("model_spec.kernel.value").
ModelSpec modelSpecFromJson(const nlohmann::json& j, const std::string& source);

}  // namespace fieldcal::detail
