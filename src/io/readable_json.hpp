// A JSON object as aligned `name = value unit` lines for the human summary. Units come from
// the key's suffix, the convention of segflow's JSON (w_s_mid_m_per_s -> "w_s_mid = ... m/s").
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace segflow {

// One line per key (nested objects indented below their key), each starting with `indent`.
std::string readable_json(const nlohmann::json& object, const std::string& indent);

}  // namespace segflow
