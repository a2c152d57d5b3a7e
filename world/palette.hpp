// The colours the world draws, read from a dataset's config attribute, for finding objects in
// frames by colour (`cslens decode`, `cslens generate --dataset`; the measures are nn/quality's):
// the table, the robot's grey, and every tool and object by name (training and evaluation). A sequence's scene holds the table, the
// robot, one tool and one object, so its pixels are classified among those four colours alone
// (scene()): with every tool and object of the world in the palette, the blurred colours of a
// decoded object would often be taken for an object that is not even on the table.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "core/dataset.hpp"
#include "core/rgb.hpp"

namespace cslens::world {

struct Palette {
  Rgb table{0, 0, 0};
  std::map<std::string, Rgb> tool, object;
  // table, robot grey, the object (entry 2), the tool when known
  std::vector<Rgb> scene(const std::string& tool_name, const Rgb& object_colour) const;
};

// Throws std::runtime_error naming `path` when the config holds no readable colours.
Palette palette_from(const Dataset& d, const std::string& path);

}  // namespace cslens::world
