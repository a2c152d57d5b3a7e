#include "verdict/rule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cslens::verdict {

std::string class_of_field(const world::WorldConfig& c, const std::string& field) {
  if (field == kShortObject || field == kTallObject) return field;
  return object_class(c, field);
}

std::string trained_tool_like(const world::WorldConfig& c, const std::string& tool) {
  const world::ToolSpec& t = c.tool(tool);
  std::string best;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& name : c.training_tools) {
    const world::ToolSpec& k = c.tool(name);
    if (k.has_head != t.has_head) continue;
    const double d = std::abs(k.handle_length - t.handle_length) + (t.has_head ? std::abs(k.head_half_width - t.head_half_width) : 0);
    if (name == tool) return name;
    if (d < best_d) best_d = d, best = name;
  }
  if (best.empty())
    throw std::invalid_argument("the world config has no training tool " + std::string(t.has_head ? "with" : "without") +
                                " a head like '" + tool + "'");
  return best;
}

std::vector<Combination> feasible(const world::WorldConfig& c, const Labels& train, const std::string& cls,
                                  const std::string& effect) {
  std::vector<Combination> out;
  for (size_t n = 0; n < train.name.size(); ++n) {
    if (train.effect[n] != effect || object_class(c, train.object[n]) != cls) continue;
    Combination k{train.tool[n], cls, train.action[n], 0};
    if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  }
  return out;
}

int departure(const world::WorldConfig& c, const Combination& k, const std::string& performed_tool,
              const std::string& performed_action) {
  const world::ActionSpec& a = c.action(k.action);
  const world::ActionSpec& p = c.action(performed_action);
  return int(k.tool != trained_tool_like(c, performed_tool)) + int(a.kind != p.kind) +
         int(std::abs(a.hand_height - p.hand_height) > 1e-9);
}

std::vector<Combination> acceptable(const world::WorldConfig& c, const Labels& train, const std::string& cls,
                                    const std::string& effect, const std::string& performed_tool,
                                    const std::string& performed_action) {
  std::vector<Combination> f = feasible(c, train, cls, effect);
  int best = std::numeric_limits<int>::max();
  for (auto& k : f) best = std::min(best, k.departure = departure(c, k, performed_tool, performed_action));
  std::vector<Combination> out;
  for (auto& k : f)
    if (k.departure == best) out.push_back(k);
  return out;
}

}  // namespace cslens::verdict
