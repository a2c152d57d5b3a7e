#include "world/config.hpp"

#include <limits>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "world/embedded.hpp"

namespace cslens::world {

using nlohmann::json;

namespace {

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("config: " + path + ": " + what);
}

const json& field(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_object()) fail(path.empty() ? "(top level)" : path, "must be an object");
  auto it = j.find(key);
  if (it == j.end()) fail(join(path, key), "missing");
  return *it;
}

double num(const json& j, const std::string& key, const std::string& path, double lo = -1e9,
           double hi = 1e9) {
  const json& v = field(j, key, path);
  if (!v.is_number()) fail(join(path, key), "must be a number");
  double x = v.get<double>();
  if (!(x >= lo && x <= hi))
    fail(join(path, key), "value " + std::to_string(x) + " is outside [" + std::to_string(lo) + ", " +
                               std::to_string(hi) + "]");
  return x;
}

double num_or(const json& j, const std::string& key, const std::string& path, double dflt,
              double lo = -1e9, double hi = 1e9) {
  return j.contains(key) ? num(j, key, path, lo, hi) : dflt;
}

std::string str(const json& j, const std::string& key, const std::string& path) {
  const json& v = field(j, key, path);
  if (!v.is_string()) fail(join(path, key), "must be a string");
  return v.get<std::string>();
}

Eigen::VectorXd vec(const json& j, const std::string& key, const std::string& path, int n) {
  const json& v = field(j, key, path);
  if (!v.is_array() || int(v.size()) != n) fail(join(path, key), "must be an array of " + std::to_string(n) + " numbers");
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    if (!v[i].is_number()) fail(join(path, key) + "[" + std::to_string(i) + "]", "must be a number");
    out[i] = v[i].get<double>();
  }
  return out;
}

Eigen::Vector3f rgb(const json& j, const std::string& path) {
  Eigen::VectorXd c = vec(j, "rgb", path, 3);
  for (int i = 0; i < 3; ++i)
    if (c[i] < 0 || c[i] > 1) fail(path + ".rgb", "components must be in [0, 1]");
  return c.cast<float>();
}

const json& array(const json& j, const std::string& key, const std::string& path) {
  const json& v = field(j, key, path);
  if (!v.is_array()) fail(join(path, key), "must be an array");
  return v;
}

ToolSpec parse_tool(const json& j, const std::string& p) {
  ToolSpec t;
  t.name = str(j, "name", p);
  t.rgb = rgb(j, p);
  t.handle_length = num(j, "handle_length", p, 0.05, 1.0);
  t.handle_half_width = num(j, "handle_half_width", p, 0.001, 0.05);
  if (j.contains("head")) {
    const json& h = j["head"];
    t.has_head = true;
    t.head_half_width = num(h, "half_width", p + ".head", 0.005, 0.3);
    t.head_half_thickness = num(h, "half_thickness", p + ".head", 0.001, 0.05);
    t.head_half_height = num(h, "half_height", p + ".head", 0.001, 0.2);
    t.head_drop = num(h, "drop", p + ".head", -0.2, 0.2);
  }
  return t;
}

ObjectSpec parse_object(const json& j, const std::string& p) {
  ObjectSpec o;
  o.name = str(j, "name", p);
  std::string shape = str(j, "shape", p);
  if (shape == "box") {
    o.shape = ObjectShape::Box;
    Eigen::VectorXd s = vec(j, "size", p, 3);
    if ((s.array() <= 0).any() || (s.array() > 1).any()) fail(p + ".size", "sizes must be in (0, 1] m");
    o.half_extents = s / 2;
  } else if (shape == "cylinder") {
    o.shape = ObjectShape::Cylinder;
    double r = num(j, "radius", p, 0.002, 0.5), h = num(j, "height", p, 0.002, 1.0);
    o.half_extents = Eigen::Vector3d(r, r, h / 2);
  } else if (shape == "sphere") {
    o.shape = ObjectShape::Sphere;
    double r = num(j, "radius", p, 0.002, 0.5);
    o.half_extents = Eigen::Vector3d::Constant(r);
  } else {
    fail(p + ".shape", "'" + shape + "' is not one of box, cylinder, sphere");
  }
  o.rgb = rgb(j, p);
  o.mass = num(j, "mass", p, 1e-4, 100);
  o.friction = num(j, "friction", p, 0, 10);
  return o;
}

std::vector<std::string> strings(const json& j, const std::string& key, const std::string& p) {
  std::vector<std::string> out;
  const json& a = array(j, key, p);
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string()) fail(join(p, key) + "[" + std::to_string(i) + "]", "must be a string");
    out.push_back(a[i].get<std::string>());
  }
  return out;
}

}  // namespace

namespace {

// The table, physics, timing, camera, placements and motion.
void parse_scene(const json& j, WorldConfig& c) {
  const json& table = field(j, "table", "");
  c.table_height = num(table, "height", "table", -1, 1);
  c.table_size = vec(table, "size", "table", 2);
  c.table_rgb = rgb(table, "table");
  c.table_friction = num(table, "friction", "table", 0, 10);

  const json& ph = field(j, "physics", "");
  c.rate_hz = num(ph, "rate_hz", "physics", 30, 5000);
  c.gravity = num(ph, "gravity", "physics", 0, 100);
  c.restitution = num(ph, "restitution", "physics", 0, 1);
  c.rolling_friction = num(ph, "rolling_friction", "physics", 0, 1);

  const json& tm = field(j, "timing", "");
  c.dt = num(tm, "dt", "timing", 0.001, 10);
  c.steps = int(num(tm, "steps", "timing", 2, 100000));
  c.hold_after_s = num_or(tm, "hold_after_s", "timing", 0.3, 0, 100);

  const json& cam = field(j, "camera", "");
  c.camera.eye = vec(cam, "eye", "camera", 3);
  c.camera.target = vec(cam, "target", "camera", 3);
  c.camera.fovy_deg = num(cam, "fovy_deg", "camera", 1, 170);
  c.camera.width = int(num(cam, "width", "camera", 1, 8192));
  c.camera.height = int(num(cam, "height", "camera", 1, 8192));
  c.camera.supersample = int(num_or(cam, "supersample", "camera", 1, 1, 8));
  if ((c.camera.eye - c.camera.target).norm() < 1e-6) fail("camera.target", "must differ from camera.eye");

  c.object_position = vec(j, "object_position", "", 2);
  c.object_jitter = num_or(j, "object_jitter", "", 0.0, 0.0, 0.05);
  c.hand_start = vec(j, "hand_start", "", 3);
  c.travel_height = num(j, "travel_height", "", 0.0, 2.0);

  const json& mo = field(j, "motion", "");
  c.pull_distance = num(mo, "pull_distance", "motion", 0.0, 1.0);
  c.push_distance = num(mo, "push_distance", "motion", 0.0, 1.0);
  c.stroke_s = num(mo, "stroke_s", "motion", 0.1, 100);
  c.tip_past_object = num(mo, "tip_past_object", "motion", -0.5, 0.5);
  c.push_clearance = num(mo, "push_clearance", "motion", 0.0, 0.5);
}

// The tools, objects and actions, the excluded combinations and the training choice.
void parse_task_lists(const json& j, WorldConfig& c) {
  const json& tools = array(j, "tools", "");
  for (size_t i = 0; i < tools.size(); ++i) c.tools.push_back(parse_tool(tools[i], "tools[" + std::to_string(i) + "]"));
  const json& objects = array(j, "objects", "");
  for (size_t i = 0; i < objects.size(); ++i)
    c.objects.push_back(parse_object(objects[i], "objects[" + std::to_string(i) + "]"));
  const json& actions = array(j, "actions", "");
  for (size_t i = 0; i < actions.size(); ++i) {
    std::string p = "actions[" + std::to_string(i) + "]";
    ActionSpec a;
    a.name = str(actions[i], "name", p);
    std::string kind = str(actions[i], "kind", p);
    if (kind == "pull") a.kind = ActionKind::Pull;
    else if (kind == "push") a.kind = ActionKind::Push;
    else fail(p + ".kind", "'" + kind + "' is not one of pull, push");
    a.hand_height = num(actions[i], "hand_height", p, 0.0, 1.0);
    c.actions.push_back(a);
  }
  if (j.contains("excluded")) {
    const json& ex = array(j, "excluded", "");
    for (size_t i = 0; i < ex.size(); ++i) {
      std::string p = "excluded[" + std::to_string(i) + "]";
      c.excluded.push_back({"", str(ex[i], "object", p), str(ex[i], "action", p)});
    }
  }
  c.training_tools = strings(j, "training_tools", "");
  c.training_objects = strings(j, "training_objects", "");
}

// The evaluation: its tool, objects, experiments and expected rows (Table II).
void parse_evaluation(const json& j, WorldConfig& c) {
  const json& ev = field(j, "evaluation", "");
  c.eval_tool = parse_tool(field(ev, "tool", "evaluation"), "evaluation.tool");
  const json& eo = array(ev, "objects", "evaluation");
  for (size_t i = 0; i < eo.size(); ++i)
    c.eval_objects.push_back(parse_object(eo[i], "evaluation.objects[" + std::to_string(i) + "]"));
  const json& ee = array(ev, "experiments", "evaluation");
  for (size_t i = 0; i < ee.size(); ++i) {
    std::string p = "evaluation.experiments[" + std::to_string(i) + "]";
    ExperimentSpec e{str(ee[i], "name", p), str(ee[i], "object", p), str(ee[i], "action", p), false};
    std::string goal = str(ee[i], "goal", p);
    if (goal == "object unmoved") e.goal_unmoved = true;
    else if (goal != "recorded") fail(p + ".goal", "'" + goal + "' is not one of recorded, object unmoved");
    c.experiments.push_back(e);
  }
  if (ev.contains("expected")) {
    const json& ex = array(ev, "expected", "evaluation");
    for (size_t i = 0; i < ex.size(); ++i) {
      std::string p = "evaluation.expected[" + std::to_string(i) + "]";
      c.expected.push_back({str(ex[i], "experiment", p), str(ex[i], "tool", p), str(ex[i], "object", p),
                            str(ex[i], "action", p), str(ex[i], "effect", p)});
    }
  }
}

// Every name the config refers to is defined in it.
void check_references(const WorldConfig& c) {
  // Cross-references.
  for (size_t i = 0; i < c.training_tools.size(); ++i) {
    bool found = false;
    for (const auto& t : c.tools) found |= t.name == c.training_tools[i];
    if (!found) fail("training_tools[" + std::to_string(i) + "]", "no tool named '" + c.training_tools[i] + "'");
  }
  for (size_t i = 0; i < c.training_objects.size(); ++i) {
    bool found = false;
    for (const auto& o : c.objects) found |= o.name == c.training_objects[i];
    if (!found) fail("training_objects[" + std::to_string(i) + "]", "no object named '" + c.training_objects[i] + "'");
  }
  for (size_t i = 0; i < c.experiments.size(); ++i) {
    const auto& e = c.experiments[i];
    std::string p = "evaluation.experiments[" + std::to_string(i) + "]";
    bool found = false;
    for (const auto& o : c.eval_objects) found |= o.name == e.object;
    if (!found) fail(p + ".object", "no evaluation object named '" + e.object + "'");
    found = false;
    for (const auto& a : c.actions) found |= a.name == e.action;
    if (!found) fail(p + ".action", "no action named '" + e.action + "'");
  }
  for (size_t i = 0; i < c.excluded.size(); ++i) {
    bool found = false;
    for (const auto& a : c.actions) found |= a.name == c.excluded[i].action;
    if (!found) fail("excluded[" + std::to_string(i) + "].action", "no action named '" + c.excluded[i].action + "'");
  }
}

}  // namespace

WorldConfig parse_config(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(std::string("config: not valid JSON: ") + e.what());
  }
  WorldConfig c;
  c.json = text;
  if (!j.is_object()) fail("(top level)", "must be a JSON object");
  if (j.contains("format") && j["format"] != "cslens-world-config") fail("format", "expected \"cslens-world-config\"");
  if (j.contains("version") && j["version"] != 1) fail("version", "this cslens reads version 1");
  c.seed = static_cast<uint64_t>(num_or(j, "seed", "", 0, 0, 4e9));
  parse_scene(j, c);
  parse_task_lists(j, c);
  parse_evaluation(j, c);
  check_references(c);
  return c;
}

WorldConfig load_config(const std::string& path) {
  if (path.empty()) return parse_config(embedded::default_config());
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("config: cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parse_config(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

const WorldConfig& default_config() {
  static const WorldConfig c = parse_config(embedded::default_config());
  return c;
}

const ToolSpec& WorldConfig::tool(const std::string& name) const {
  for (auto& t : tools) if (t.name == name) return t;
  if (eval_tool.name == name) return eval_tool;
  throw std::invalid_argument("no tool named '" + name + "' in the world config");
}

const ObjectSpec& WorldConfig::object(const std::string& name) const {
  for (auto& o : objects) if (o.name == name) return o;
  for (auto& o : eval_objects) if (o.name == name) return o;
  throw std::invalid_argument("no object named '" + name + "' in the world config");
}

std::string WorldConfig::object_class(const std::string& name) const {
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& a : actions) lowest = std::min(lowest, a.hand_height);
  return object(name).height() < lowest ? kShortObject : kTallObject;
}

const ActionSpec& WorldConfig::action(const std::string& name) const {
  for (auto& a : actions) if (a.name == name) return a;
  throw std::invalid_argument("no action named '" + name + "' in the world config");
}

bool WorldConfig::allowed(const std::string& obj, const std::string& act) const {
  for (auto& e : excluded) if (e.object == obj && e.action == act) return false;
  return true;
}

std::vector<TaskSpec> WorldConfig::training_tasks() const {
  std::vector<TaskSpec> out;
  for (auto& t : training_tools)
    for (auto& o : training_objects)
      for (auto& a : actions)
        if (allowed(o, a.name)) out.push_back({t, o, a.name});
  return out;
}

std::vector<TaskSpec> WorldConfig::evaluation_tasks() const {
  std::vector<TaskSpec> out;
  for (auto& o : eval_objects)
    for (auto& a : actions)
      if (allowed(o.name, a.name)) out.push_back({eval_tool.name, o.name, a.name});
  return out;
}

}  // namespace cslens::world
