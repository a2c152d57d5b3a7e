#include "world/palette.hpp"

#include <cmath>
#include <stdexcept>

#include "world/config.hpp"

namespace cslens::world {

namespace {

Rgb rgb_of(const Eigen::Vector3f& c) {
  return {uint8_t(std::lround(255 * c.x())), uint8_t(std::lround(255 * c.y())), uint8_t(std::lround(255 * c.z()))};
}

}  // namespace

std::vector<Rgb> Palette::scene(const std::string& tool_name, const Rgb& object_colour) const {
  std::vector<Rgb> s = {table, {128, 128, 128}, object_colour};
  auto t = tool.find(tool_name);
  if (t != tool.end()) s.push_back(t->second);
  return s;
}

Palette palette_from(const Dataset& d, const std::string& path) {
  if (d.config_json.empty())
    throw std::runtime_error(path + ": no world config attribute, so no object colours (a dataset of cslens simulate has one)");
  WorldConfig c;
  try {
    c = parse_config(d.config_json);  // the world's own parser
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read object colours from the config attribute: " + e.what());
  }
  Palette p;
  p.table = rgb_of(c.table_rgb);
  for (const auto& t : c.tools) p.tool[t.name] = rgb_of(t.rgb);
  for (const auto& o : c.objects) p.object[o.name] = rgb_of(o.rgb);
  if (!c.eval_tool.name.empty()) p.tool[c.eval_tool.name] = rgb_of(c.eval_tool.rgb);
  for (const auto& o : c.eval_objects) p.object[o.name] = rgb_of(o.rgb);
  return p;
}

}  // namespace cslens::world
