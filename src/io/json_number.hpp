// A number for segflow's JSON output: NaN and infinities (not computed, not reached) as null,
// since JSON has no literal for them.
#pragma once
#include <cmath>
#include <nlohmann/json.hpp>

namespace segflow {

inline nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace segflow
