#include "scene_palette.hpp"

#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace cslens::cli {

namespace {

nn::Rgb rgb_of(const nlohmann::json& j) {
  return {uint8_t(std::lround(255 * j.at(0).get<double>())), uint8_t(std::lround(255 * j.at(1).get<double>())),
          uint8_t(std::lround(255 * j.at(2).get<double>()))};
}

}  // namespace

std::vector<nn::Rgb> Palette::scene(const std::string& tool_name, const nn::Rgb& object_colour) const {
  std::vector<nn::Rgb> s = {table, {128, 128, 128}, object_colour};
  auto t = tool.find(tool_name);
  if (t != tool.end()) s.push_back(t->second);
  return s;
}

Palette palette_from(const Dataset& d, const std::string& path) {
  Palette p;
  try {
    const auto cfg = nlohmann::json::parse(d.config_json);
    p.table = rgb_of(cfg.at("table").at("rgb"));
    for (const auto& t : cfg.at("tools")) p.tool[t.at("name").get<std::string>()] = rgb_of(t.at("rgb"));
    for (const auto& o : cfg.at("objects")) p.object[o.at("name").get<std::string>()] = rgb_of(o.at("rgb"));
    if (cfg.contains("evaluation")) {
      const auto& ev = cfg["evaluation"];
      p.tool[ev.at("tool").at("name").get<std::string>()] = rgb_of(ev.at("tool").at("rgb"));
      for (const auto& o : ev.at("objects")) p.object[o.at("name").get<std::string>()] = rgb_of(o.at("rgb"));
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read object colours from the config attribute: " + e.what());
  }
  return p;
}

}  // namespace cslens::cli
