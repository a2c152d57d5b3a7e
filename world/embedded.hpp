// Data files compiled into the toolkit so that `cslens` runs from any directory:
// world/nextage_right_arm.urdf and world/default_config.json.
#pragma once
#include <string>

namespace cslens::world::embedded {
const std::string& nextage_urdf();
const std::string& default_config();
}  // namespace cslens::world::embedded
