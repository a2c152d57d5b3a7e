// The world is data: tools, objects, actions, camera, placements and physics from a JSON config.
// world/default_config.json ships compiled in; `--config FILE` replaces it. Every field is
// documented in README.md ("World config"). Errors name the field: "config: objects[2].size: ...".
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace cslens::world {

struct ToolSpec {
  std::string name;
  Eigen::Vector3f rgb;
  double handle_length = 0.30;      // m, from the grip along tool x
  double handle_half_width = 0.008; // m, half of the square section
  bool has_head = false;            // rake: a crossbar at the tip spanning tool y
  double head_half_width = 0.06, head_half_thickness = 0.008, head_half_height = 0.03;
  double head_drop = 0.03;          // m, head centre below the handle axis
};

enum class ObjectShape { Box, Cylinder, Sphere };

struct ObjectSpec {
  std::string name;
  ObjectShape shape = ObjectShape::Box;
  Eigen::Vector3d half_extents{0.025, 0.025, 0.02};  // box: half sizes; cylinder: (r, r, h/2); sphere: (r, r, r)
  Eigen::Vector3f rgb;
  double mass = 0.1, friction = 0.5;
  double height() const { return 2 * half_extents.z(); }
  double radius_xy() const { return std::max(half_extents.x(), half_extents.y()); }
};

enum class ActionKind { Pull, Push };

struct ActionSpec {
  std::string name;
  ActionKind kind = ActionKind::Pull;
  double hand_height = 0.065;  // m above the table
};

struct CameraSpec {
  Eigen::Vector3d eye, target;
  double fovy_deg = 58;
  int width = 64, height = 48, supersample = 2;
};

struct ExperimentSpec {
  std::string name, object, action;
  bool goal_unmoved = false;  // "object unmoved": goal drawn with the object at its start pose
};

struct ExpectedSpec { std::string experiment, tool, object, action, effect; };

struct TaskSpec { std::string tool, object, action; };

struct WorldConfig {
  uint64_t seed = 0;
  double table_height = 0, table_friction = 0.5;
  Eigen::Vector2d table_size{1.2, 1.4};
  Eigen::Vector3f table_rgb;
  double rate_hz = 240, gravity = 9.81, restitution = 0.1, rolling_friction = 0.0005;
  double dt = 0.1, hold_after_s = 0.3;
  int steps = 144;
  CameraSpec camera;
  Eigen::Vector2d object_position;
  double object_jitter = 0;    // m, seeded placement noise (0: the same spot every time)
  Eigen::Vector3d hand_start;  // x, y, z above the table
  double travel_height = 0.22;
  double pull_distance = 0.23, push_distance = 0.30, stroke_s = 5.0, tip_past_object = 0.03,
         push_clearance = 0.02;
  std::vector<ToolSpec> tools;
  std::vector<ObjectSpec> objects;
  std::vector<ActionSpec> actions;
  std::vector<TaskSpec> excluded;  // object/action pairs never performed (tool empty = any tool)
  std::vector<std::string> training_tools, training_objects;
  ToolSpec eval_tool;
  std::vector<ObjectSpec> eval_objects;
  std::vector<ExperimentSpec> experiments;
  std::vector<ExpectedSpec> expected;
  std::string json;  // the config text as read

  const ToolSpec& tool(const std::string& name) const;      // training or evaluation tool
  const ObjectSpec& object(const std::string& name) const;  // training or evaluation object
  const ActionSpec& action(const std::string& name) const;
  // "short object" when the object is lower than the lowest stroke (a high and a low stroke both
  // pass over it), else "tall object": the object classes of the paper's Table II.
  std::string object_class(const std::string& object) const;
  bool allowed(const std::string& object, const std::string& action) const;
  std::vector<TaskSpec> training_tasks() const;    // tools x objects x actions minus excluded
  std::vector<TaskSpec> evaluation_tasks() const;  // eval tool x eval objects x allowed actions
};

inline constexpr const char* kShortObject = "short object";
inline constexpr const char* kTallObject = "tall object";

WorldConfig parse_config(const std::string& json_text);  // throws std::invalid_argument naming the field
WorldConfig load_config(const std::string& path);         // "" = the embedded default
const WorldConfig& default_config();

}  // namespace cslens::world
