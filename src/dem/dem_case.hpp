// Reading a DEM case: `scene.kind` picks the scene, whose keys join the common ones below
// (contact laws, their parameters, the particle material, the time step), then the whole case is
// validated like a continuum case (file:line:column, key, allowed range; exit status 2).
#pragma once
#include <string>
#include <vector>

#include "core/case.hpp"
#include "dem/engine.hpp"

namespace segflow::dem {

// The parameters of the chosen normal law (e.g. hertz_damped's restitution) form the table [contact].
Schema dem_schema(const std::string& scene, const std::string& bridge_law, const std::string& normal_law = "thornton");
Case load_dem_case(const RawCase& raw);

// [material] -> Material ("material" table, or another table with the same keys).
Material material_from(const Case& c, const std::string& table = "material");
// [dem] -> EngineConfig (laws, their parameters, dt, gravity off by default for scenes to set).
EngineConfig engine_config_from(const Case& c);

}  // namespace segflow::dem
