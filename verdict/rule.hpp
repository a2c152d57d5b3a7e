// Which detections satisfy the paper's condition (Table II), generalised to any recognised sequence.
//
// The paper judges a detection of (tool, object, action) against the effect it was shown: in
// experiment A the box slides toward the robot, so only a rake's low pull on a short object fits;
// in experiment B nothing moves, so a stick's low pull or a rake's high pull on a short object fit,
// "the least difference from the setting" of the task the robot actually performed. Here:
//   object class   "short object" when the object is lower than the lowest hand height of the
//                  world's actions (the tool's stroke passes above it), else "tall object"
//   feasible       (tool, action) is feasible for an effect on an object class when a trained task
//                  with that tool and action on an object of that class produced that effect
//                  (read from the training labels, never from the task names)
//   departure      how far a combination is from the performed task: +1 if the tool differs, +1 if
//                  the action's kind (pull/push) differs, +1 if its hand height differs; the tool
//                  performed with is an unknown one, counted as the trained tool of its shape
//   acceptable     the feasible combinations of the least departure
// For the default world this gives exactly Table II for A and B (a test checks it).
#pragma once
#include <string>
#include <vector>

#include "core/dataset.hpp"
#include "world/config.hpp"

namespace cslens::verdict {

using world::kShortObject;
using world::kTallObject;

struct Combination {
  std::string tool, object_class, action;
  int departure = 0;  // from the performed task (acceptable() fills it)
  bool operator==(const Combination& o) const {
    return tool == o.tool && object_class == o.object_class && action == o.action;
  }
};

// "short object" or "tall object" for an object of the config (training or evaluation).
inline std::string object_class(const world::WorldConfig& c, const std::string& object) { return c.object_class(object); }
// The class of an expected row's object field: a class name as it stands, or an object's class.
std::string class_of_field(const world::WorldConfig& c, const std::string& object_or_class);
// The training tool of the same shape as `tool` (with or without a head), nearest in handle length;
// a training tool maps to itself. Throws std::invalid_argument when the config has none of that shape.
std::string trained_tool_like(const world::WorldConfig& c, const std::string& tool);

// Every (tool, action) of the training labels that produced `effect` on an object of `object_class`.
std::vector<Combination> feasible(const world::WorldConfig& c, const Labels& train, const std::string& object_class,
                                  const std::string& effect);
int departure(const world::WorldConfig& c, const Combination& k, const std::string& performed_tool,
              const std::string& performed_action);
// The feasible combinations nearest the performed task (departure filled in).
std::vector<Combination> acceptable(const world::WorldConfig& c, const Labels& train, const std::string& object_class,
                                    const std::string& effect, const std::string& performed_tool,
                                    const std::string& performed_action);

}  // namespace cslens::verdict
