// What the figures read from a run: the datasets, the experiments and their expected tasks, the
// generated motions and predicted frames of the MTRNN, with checks that name file, field and range.
//
// Dimension legend: N = training sequences, E = experiments, T = steps, D = joints (6),
//                   H x W x 3 = camera frame.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "core/dataset.hpp"
#include "figures/run_dir.hpp"
#include "world/config.hpp"

namespace cslens::figures {

// Index of experiment `name` in the evaluation set; throws std::invalid_argument listing the names.
int experiment_index(const Dataset& eval, const std::string& name);

// The expected combination (paper, Table 2) of an experiment: the k-th experiment of a letter
// ("B_X" is the first B, "B_Y" the second) takes the k-th expected row of that letter (the last
// one when there are fewer rows). Throws std::invalid_argument when the letter has no row.
Expected expected_for(const Dataset& eval, const std::string& experiment);

// The training sequence whose labels match `e`: same tool and action, and the object named, or for
// an object class ("short object", "tall object": WorldConfig::object_class) a trained object of
// that class, a box first. Throws std::invalid_argument if none.
int target_sequence(const Dataset& train, const Expected& e, const world::WorldConfig& config);

// The experiment a figure shows unless told otherwise: `paper` (e.g. "A_X") when the evaluation set
// has it, else the set's first experiment (its last with `last`); `paper` when the set has none.
std::string default_experiment(const Dataset& eval, const std::string& paper, bool last);

// The world config a dataset was recorded with (its `config` attribute), else the default world.
world::WorldConfig config_of(const Dataset& d);

// Per-joint min and max over all sequences and steps: (D) each.
void joint_bounds(const Dataset& d, std::vector<float>& lo, std::vector<float>& hi);

// "0,20,40" -> steps; each must lie in 0..T-1 (std::invalid_argument naming the step and range).
std::vector<int> parse_steps(const std::string& list, int T);
void check_steps(const std::vector<int>& steps, int T);

struct GeneratedJoints {  // recognized.h5 /generated/joints
  std::vector<std::string> names;  // (E)
  int T = 0, D = 0;
  std::vector<float> joints;       // (E, T, D) radians
  const float* of(int e) const { return joints.data() + size_t(e) * T * D; }
  int index(const std::string& name) const;  // -1 when absent
};

struct PredictedFrames {  // generated.h5 /frames
  std::vector<std::string> names;  // (B)
  int T = 0, H = 0, W = 0;
  std::vector<uint8_t> frames;     // (B, T, H, W, 3)
  const uint8_t* frame(int b, int t) const { return frames.data() + (size_t(b) * T + t) * H * W * 3; }
  int index(const std::string& name) const;
};

// Throw MissingInput naming the file (and the command that writes it) when absent or incomplete.
GeneratedJoints read_generated_joints(const RunDir& run);
PredictedFrames read_predicted_frames(const RunDir& run);

// A run's inputs, each read on first use.
class RunData {
 public:
  explicit RunData(RunDir run) : run_(std::move(run)) {}
  const RunDir& run() const { return run_; }
  const Dataset& world();
  const Dataset& eval();
  const world::WorldConfig& config();  // from world.h5's config attribute, else the default world
  const GeneratedJoints* generated();  // nullptr when the run has none (reason in missing_generated())
  const PredictedFrames* predicted();
  const std::string& missing_generated() const { return missing_gen_; }
  const std::string& missing_predicted() const { return missing_pred_; }

 private:
  RunDir run_;
  std::unique_ptr<Dataset> world_, eval_;
  std::unique_ptr<world::WorldConfig> config_;
  std::unique_ptr<GeneratedJoints> gen_;
  std::unique_ptr<PredictedFrames> pred_;
  bool gen_tried_ = false, pred_tried_ = false;
  std::string missing_gen_, missing_pred_;
};

}  // namespace cslens::figures

namespace cslens::figures {

// Frames named by "FILE.h5:KEY" for `cslens frames`:
//   a dataset (world.h5, eval.h5):  KEY = sequence index, sequence name (/labels/name), an
//                                   experiment name (its recorded sequence) or goal:NAME (one frame)
//   generated.h5 (/frames):         KEY = index or name (/names)
// Throws std::invalid_argument listing the valid keys, std::runtime_error for unreadable files.
struct FrameSequence {
  int T = 0, H = 0, W = 0;
  std::vector<uint8_t> frames;  // (T, H, W, 3)
  std::string label;            // "world.h5: rake/short box/pull low"
};
FrameSequence load_frames(const std::string& spec);

}  // namespace cslens::figures
