#include "figures/inputs.hpp"

#include "mtrnn/results_io.hpp"
#include "nn/frames_file.hpp"

#include <algorithm>
#include <sstream>


namespace cslens::figures {
namespace {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}
}  // namespace

int experiment_index(const Dataset& eval, const std::string& name) {
  for (size_t i = 0; i < eval.experiment_name.size(); ++i)
    if (eval.experiment_name[i] == name) return int(i);
  throw std::invalid_argument("unknown experiment '" + name + "'; the evaluation set has: " + join(eval.experiment_name));
}

Expected expected_for(const Dataset& eval, const std::string& experiment) {
  experiment_index(eval, experiment);
  const std::string letter = experiment.substr(0, experiment.find('_'));
  int k = 0;  // position among the experiments of this letter
  for (auto& n : eval.experiment_name) {
    if (n == experiment) break;
    if (n.substr(0, n.find('_')) == letter) ++k;
  }
  std::vector<Expected> rows;
  for (auto& e : eval.expected)
    if (e.experiment == letter) rows.push_back(e);
  if (rows.empty()) throw std::invalid_argument("no expected combination for experiment " + letter + " in the evaluation set");
  return rows[std::min<size_t>(k, rows.size() - 1)];
}

int target_sequence(const Dataset& d, const Expected& e, const world::WorldConfig& config) {
  const Labels& l = d.labels;
  auto find = [&](auto object_ok) {
    for (int n = 0; n < d.N; ++n)
      if (l.tool[n] == e.tool && l.action[n] == e.action && object_ok(l.object[n])) return n;
    return -1;
  };
  int n = find([&](const std::string& o) { return o == e.object; });
  if (n < 0 && (e.object == world::kShortObject || e.object == world::kTallObject)) {
    auto of_class = [&](const std::string& o, bool box_only) {
      try {
        return config.object_class(o) == e.object && (!box_only || config.object(o).shape == world::ObjectShape::Box);
      } catch (const std::invalid_argument&) {
        return false;  // an object the config does not know
      }
    };
    n = find([&](const std::string& o) { return of_class(o, true); });
    if (n < 0) n = find([&](const std::string& o) { return of_class(o, false); });
  }
  if (n < 0)
    throw std::invalid_argument("no training sequence with tool '" + e.tool + "', object '" + e.object + "', action '" +
                                e.action + "' (expected for experiment " + e.experiment + ")");
  return n;
}

std::string default_experiment(const Dataset& eval, const std::string& paper, bool last) {
  const auto& names = eval.experiment_name;
  if (names.empty() || std::find(names.begin(), names.end(), paper) != names.end()) return paper;
  return last ? names.back() : names.front();
}

world::WorldConfig config_of(const Dataset& d) {
  return d.config_json.empty() ? world::default_config() : world::parse_config(d.config_json);
}

void joint_bounds(const Dataset& d, std::vector<float>& lo, std::vector<float>& hi) {
  lo.assign(d.D, 1e30f), hi.assign(d.D, -1e30f);
  for (size_t i = 0; i < size_t(d.N) * d.T; ++i)
    for (int j = 0; j < d.D; ++j) lo[j] = std::min(lo[j], d.joints[i * d.D + j]), hi[j] = std::max(hi[j], d.joints[i * d.D + j]);
}

void check_steps(const std::vector<int>& steps, int T) {
  if (steps.empty()) throw std::invalid_argument("no time steps given");
  for (int s : steps)
    if (s < 0 || s >= T)
      throw std::invalid_argument("time step " + std::to_string(s) + " is outside the valid range 0.." + std::to_string(T - 1));
}

std::vector<int> parse_steps(const std::string& list, int T) {
  std::vector<int> out;
  std::stringstream ss(list);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    size_t pos = 0;
    int v = 0;
    try {
      v = std::stoi(tok, &pos);
    } catch (const std::exception&) {
      pos = 0;
    }
    if (pos == 0 || tok.find_first_not_of(" ", pos) != std::string::npos)
      throw std::invalid_argument("bad time step '" + tok + "' in '" + list + "' (expected numbers 0.." +
                                  std::to_string(T - 1) + " separated by commas)");
    out.push_back(v);
  }
  check_steps(out, T);
  return out;
}

int GeneratedJoints::index(const std::string& n) const {
  auto it = std::find(names.begin(), names.end(), n);
  return it == names.end() ? -1 : int(it - names.begin());
}
int PredictedFrames::index(const std::string& n) const {
  auto it = std::find(names.begin(), names.end(), n);
  return it == names.end() ? -1 : int(it - names.begin());
}

GeneratedJoints read_generated_joints(const RunDir& run) {
  const std::string path = run.require("recognized.h5");
  mtrnn::Recognized r = mtrnn::read_recognized(path);
  GeneratedJoints g;
  g.names = std::move(r.names);
  g.joints = std::move(r.joints);
  g.T = r.T, g.D = r.D;
  return g;
}

PredictedFrames read_predicted_frames(const RunDir& run) {
  const std::string path = run.require("generated.h5");
  mtrnn::GeneratedFile f = mtrnn::read_generated(path);
  if (f.g.frames.empty())
    throw MissingInput(path + " has no /frames (generated without a CAE); make it with: " +
                       command_for("generated.h5", run.dir()));
  PredictedFrames p;
  p.frames = std::move(f.g.frames);
  p.names = std::move(f.g.names);
  p.T = f.g.T, p.H = f.g.H, p.W = f.g.W;
  return p;
}

const Dataset& RunData::world() {
  if (!world_) world_ = std::make_unique<Dataset>(read_dataset(run_.require("world.h5")));
  return *world_;
}
const Dataset& RunData::eval() {
  if (!eval_) {
    eval_ = std::make_unique<Dataset>(read_dataset(run_.require("eval.h5")));
    if (eval_->experiment_name.empty())
      throw std::runtime_error(run_.path("eval.h5") + " has no /experiments; make it with: " + command_for("eval.h5", run_.dir()));
  }
  return *eval_;
}
const world::WorldConfig& RunData::config() {
  if (!config_) {
    config_ = std::make_unique<world::WorldConfig>(config_of(world()));
  }
  return *config_;
}
const GeneratedJoints* RunData::generated() {
  if (!gen_tried_) {
    gen_tried_ = true;
    try {
      gen_ = std::make_unique<GeneratedJoints>(read_generated_joints(run_));
    } catch (const MissingInput& e) {
      missing_gen_ = e.what();
    }
  }
  return gen_.get();
}
const PredictedFrames* RunData::predicted() {
  if (!pred_tried_) {
    pred_tried_ = true;
    try {
      pred_ = std::make_unique<PredictedFrames>(read_predicted_frames(run_));
    } catch (const MissingInput& e) {
      missing_pred_ = e.what();
    }
  }
  return pred_.get();
}

}  // namespace cslens::figures

namespace cslens::figures {
namespace {
int key_index(const std::string& key, const std::vector<std::string>& names, const std::string& file) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == key) return int(i);
  size_t pos = 0;
  int v = -1;
  try {
    v = std::stoi(key, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos == key.size() && v >= 0 && v < int(names.size())) return v;
  throw std::invalid_argument(file + ": no sequence '" + key + "'; give an index 0.." + std::to_string(names.size() - 1) +
                              " or one of: " + join(names));
}
}  // namespace

FrameSequence load_frames(const std::string& spec) {
  const size_t colon = spec.rfind(".h5:");
  if (colon == std::string::npos)
    throw std::invalid_argument("frames: '" + spec + "' is not FILE.h5:KEY (e.g. runs/r/world.h5:0 or runs/r/eval.h5:goal:A_X)");
  const std::string file = spec.substr(0, colon + 3), key = spec.substr(colon + 4);
  const std::string format = mtrnn::format_of(file);
  if (format == mtrnn::kGenerationFormat) {
    mtrnn::GeneratedFile g = mtrnn::read_generated(file);  // the format's one reader
    if (g.g.frames.empty())
      throw std::invalid_argument(file + " has no /frames (generated without a CAE: rerun cslens generate with --cae)");
    const int b = key_index(key, g.g.names, file);
    FrameSequence s;
    s.T = g.g.T, s.H = g.g.H, s.W = g.g.W;
    const size_t n = size_t(s.T) * s.H * s.W * 3;
    s.frames.assign(g.g.frames.begin() + long(n * b), g.g.frames.begin() + long(n * (b + 1)));
    s.label = file + ": " + g.g.names[b];
    return s;
  }
  if (format == nn::kFramesFormat) {  // decode --out: KEY is the sequence index
    nn::FramesFile fr = nn::read_frames(file);
    std::vector<std::string> names;
    for (int n = 0; n < fr.N; ++n) names.push_back(std::to_string(n));
    const int b = key_index(key, names, file);
    if (fr.C != 3) throw std::invalid_argument(file + ": frames of " + std::to_string(fr.C) + " channels, expected 3");
    FrameSequence s;
    s.T = fr.T, s.H = fr.H, s.W = fr.W;
    const size_t n = size_t(s.T) * s.H * s.W * 3;
    s.frames.assign(fr.images.begin() + long(n * b), fr.images.begin() + long(n * (b + 1)));
    s.label = file + ": sequence " + std::to_string(b);
    return s;
  }
  if (format != kDatasetFormat)
    throw std::invalid_argument(file + " has format '" + format + "'; frames come from a cslens-dataset, cslens-generation or cslens-frames file");
  const Dataset d = read_dataset(file);
  FrameSequence s;
  s.H = d.H, s.W = d.W;
  if (key.rfind("goal:", 0) == 0) {
    const int e = key_index(key.substr(5), d.experiment_name, file + " /experiments/name");
    s.T = 1;
    s.frames.assign(d.goal_images.begin() + d.frame_size() * e, d.goal_images.begin() + d.frame_size() * (e + 1));
    s.label = "goal of " + d.experiment_name[e];
    return s;
  }
  int n = -1;
  for (size_t e = 0; e < d.experiment_name.size(); ++e)
    if (d.experiment_name[e] == key) n = d.experiment_sequence[e];
  if (n < 0) n = key_index(key, d.labels.name, file);
  s.T = d.T;
  s.frames.assign(d.frame(n, 0), d.frame(n, 0) + d.frame_size() * d.T);
  s.label = d.labels.name[n];
  return s;
}

}  // namespace cslens::figures
