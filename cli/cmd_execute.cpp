// cslens execute: play generated joint angles in the world with a tool and an object, and report
// the effect the physics produces (as the paper ran its generated motions on the robot).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "core/dataset.hpp"
#include "core/thread_team.hpp"
#include "mtrnn/results_io.hpp"
#include "world/config.hpp"
#include "world/simulate.hpp"

namespace cslens::cli {

namespace {

struct ExecuteOptions {
  std::string generated, out, config, tool, object;
  std::vector<std::string> names;
  int threads = 2;
  bool json = false;
};

struct Motions {
  std::vector<std::string> names;        // (B)
  std::vector<float> joints;             // (B, T, 6) radians
  int B = 0, T = 0;
};

// The joint angles of generated.h5 or recognized.h5, read by their formats' readers.
Motions read_motions(const std::string& path) {
  const std::string format = mtrnn::format_of(path);
  Motions m;
  int D = 0;
  if (format == mtrnn::kRecognitionFormat) {
    mtrnn::Recognized r = mtrnn::read_recognized(path);
    m.names = std::move(r.names), m.joints = std::move(r.joints), m.T = r.T, D = r.D;
  } else if (format == mtrnn::kGenerationFormat) {
    mtrnn::GeneratedFile g = mtrnn::read_generated(path);
    m.names = std::move(g.g.names), m.joints = std::move(g.g.joints), m.T = g.g.T, D = g.g.D;
  } else {
    throw std::runtime_error(path + ": format '" + format + "' is neither " + mtrnn::kGenerationFormat + " (cslens generate) nor " +
                             mtrnn::kRecognitionFormat + " (cslens recognize)");
  }
  m.B = int(m.names.size());
  if (D != 6)
    throw std::runtime_error(path + ": its motions have " + std::to_string(D) + " joints, the arm 6");
  return m;
}

void run(const ExecuteOptions& o) {
  world::WorldConfig c = world::load_config(o.config);
  Motions m = read_motions(o.generated);
  std::vector<int> pick;
  if (o.names.empty()) {
    for (int b = 0; b < m.B; ++b) pick.push_back(b);
  } else {
    for (auto& n : o.names) {
      auto it = std::find(m.names.begin(), m.names.end(), n);
      if (it == m.names.end()) {
        std::string known;
        for (auto& k : m.names) known += (known.empty() ? "" : ", ") + k;
        throw std::invalid_argument("--name " + n + " is not in " + o.generated + " (it holds: " + known + ")");
      }
      pick.push_back(int(it - m.names.begin()));
    }
  }
  c.steps = m.T;
  // Each sequence's tool and object first (any error before a motion is played), then the motions
  // on o.threads workers, each played in a world and camera of its own, so the recordings do not
  // depend on the thread count; they are written and printed in the sequences' order.
  std::vector<std::string> tools(pick.size()), objects(pick.size());
  for (size_t i = 0; i < pick.size(); ++i) {
    const int b = pick[i];
    // The tool and object: given, or those of the evaluation experiment of that name.
    std::string tool = o.tool, object = o.object;
    for (auto& e : c.experiments)
      if (e.name == m.names[b]) {
        if (tool.empty()) tool = c.eval_tool.name;
        if (object.empty()) object = e.object;
      }
    // A sequence named after a recorded task ("unknown rake/box X/pull low", as recognize --targets
    // recorded names them) is played with that task's tool and object.
    const size_t s1 = m.names[b].find('/'), s2 = s1 == std::string::npos ? s1 : m.names[b].find('/', s1 + 1);
    if ((tool.empty() || object.empty()) && s2 != std::string::npos) {
      const std::string t = m.names[b].substr(0, s1), obj = m.names[b].substr(s1 + 1, s2 - s1 - 1);
      try {
        c.tool(t), c.object(obj);
        if (tool.empty()) tool = t;
        if (object.empty()) object = obj;
      } catch (const std::exception&) {
      }
    }
    if (tool.empty() || object.empty())
      throw std::invalid_argument("sequence '" + m.names[b] + "' is neither an experiment of the world config nor a task "
                                  "'tool/object/action' of its tools and objects: give --tool and --object");
    tools[i] = tool, objects[i] = object;
  }
  std::vector<world::Recording> recs(pick.size());
  // Each motion in a world of its own, side by side; the first sequence's error, whatever the threads.
  for_each_index(long(pick.size()), o.threads, [&] {
    return [&](long i) {
      try {
        std::vector<world::Joints> frames(m.T);
        for (int t = 0; t < m.T; ++t)
          for (int j = 0; j < 6; ++j) frames[t][j] = m.joints[(size_t(pick[i]) * m.T + t) * 6 + j];
        recs[size_t(i)] = world::execute_frames(c, tools[size_t(i)], objects[size_t(i)], frames);
      } catch (const std::exception& e) {
        throw std::runtime_error("sequence '" + m.names[pick[size_t(i)]] + "': " + e.what());
      }
    };
  });
  Dataset d = world::empty_dataset(c, "execution");
  nlohmann::json results = nlohmann::json::array();
  for (size_t i = 0; i < pick.size(); ++i) {
    const int b = pick[i];
    const world::Recording& r = recs[i];
    world::append_recording(d, r, m.names[b]);  // labels: tool, object, action "executed", effect
    results.push_back({{"name", m.names[b]}, {"tool", tools[i]}, {"object", objects[i]}, {"effect", r.effect.effect},
                       {"dx_m", r.effect.dx}, {"dy_m", r.effect.dy}, {"tilt_deg", r.effect.tilt_deg}});
    if (!o.json)
      std::printf("%-10s %-14s %-10s -> %-16s dx %6.1f cm  dy %6.1f cm  tilt %3.0f deg\n", m.names[b].c_str(),
                  tools[i].c_str(), objects[i].c_str(), r.effect.effect.c_str(), r.effect.dx * 100, r.effect.dy * 100,
                  r.effect.tilt_deg);
  }
  if (!o.out.empty()) write_dataset(o.out, d);
  if (o.json) std::printf("%s\n", nlohmann::json{{"executed", results}, {"out", o.out}}.dump().c_str());
  else if (!o.out.empty()) std::printf("wrote %s\n", o.out.c_str());
}

}  // namespace

void add_execute(CLI::App& app) {
  auto o = std::make_shared<ExecuteOptions>();
  auto* c = app.add_subcommand("execute", "Play generated joint angles in the world and measure the effect");
  c->add_option("--generated,--recognized", o->generated, "generated.h5 (cslens generate) or recognized.h5 (cslens recognize)")
      ->required()->check(CLI::ExistingFile);
  c->add_option("--name", o->names, "sequence to play (repeatable; default: all)");
  c->add_option("--tool", o->tool, "tool to hold (default: the evaluation tool for an experiment)");
  c->add_option("--object", o->object, "object on the table (default: the experiment's object)");
  c->add_option("--config", o->config, "World config JSON (default: the embedded one)")->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "executed.h5: the recording, in the dataset layout (kind 'execution')");
  c->add_option("--threads", o->threads, "motions played side by side (the recordings do not depend on it)")
      ->capture_default_str()->check(CLI::Range(1, 256));
  c->add_flag("--json", o->json, "Print one JSON object");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
