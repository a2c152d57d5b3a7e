// The sensory-motor dataset: what the world records and every model trains on.
//
// Dimension legend:  N = sequences, T = time steps (144), H x W x C = frame (48 x 64 x 3),
//                    D = joints (6), E = experiments of the evaluation set.
// HDF5 layout (format "cslens-dataset", version 1), documented in README.md:
//   /images            uint8   [N, T, H, W, C]   RGB, row 0 at the top
//   /joints            float32 [N, T, D]         radians
//   /object_pose       float32 [N, T, 7]         x y z (m), qx qy qz qw
//   /labels/{tool,object,action,effect,name}     variable-length UTF-8 strings [N]
//   root attributes: format, format_version, dt, seed, config (JSON text), kind
// The evaluation set adds:
//   /experiments/name      strings [E]   e.g. "A_X"
//   /experiments/sequence  int32   [E]   the recorded sequence whose first frame is the initial state
//   /experiments/goal      uint8   [E, H, W, C]  goal image
//   /experiments/expected/{experiment,tool,object,action,effect}  strings [K] (paper's Table 2)
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"

namespace cslens {

inline constexpr const char* kDatasetFormat = "cslens-dataset";
inline constexpr int kDatasetVersion = 1;

struct Labels {
  std::vector<std::string> tool, object, action, effect, name;  // each [N]
  const std::vector<std::string>& column(const std::string& factor) const;  // throws on unknown
  void append(const Labels& more);  // more's sequences after these
};

// /labels/{tool,object,action,effect,name} under `g`, as every cslens file with sequences stores them.
void write_labels(H5::Group& g, const Labels& l);
Labels read_labels(const H5::Group& g);  // throws std::runtime_error naming a missing column

struct Expected {  // one acceptable combination of the four factors for an experiment
  std::string experiment, tool, object, action, effect;
};

struct Dataset {
  int N = 0, T = 0, H = 0, W = 0, C = 3, D = 6;
  std::vector<uint8_t> images;     // (N, T, H, W, C)
  std::vector<float> joints;       // (N, T, D)
  std::vector<float> object_pose;  // (N, T, 7)
  Labels labels;
  double dt = 0.1;
  uint64_t seed = 0;
  std::string config_json;
  std::string kind = "training";  // "training" or "evaluation"

  // Evaluation set only.
  std::vector<std::string> experiment_name;  // (E)
  std::vector<int32_t> experiment_sequence;  // (E)
  std::vector<uint8_t> goal_images;          // (E, H, W, C)
  std::vector<Expected> expected;

  size_t frame_size() const { return size_t(H) * W * C; }
  const uint8_t* frame(int n, int t) const { return images.data() + (size_t(n) * T + t) * frame_size(); }
  uint8_t* frame(int n, int t) { return images.data() + (size_t(n) * T + t) * frame_size(); }
  const float* joint(int n, int t) const { return joints.data() + (size_t(n) * T + t) * D; }
  const float* pose(int n, int t) const { return object_pose.data() + (size_t(n) * T + t) * 7; }

  // Throws std::invalid_argument naming the inconsistent field; with_images false: `images` may be
  // empty (a dataset read without its frames).
  void validate(bool with_images = true) const;
};

// Writes atomically (temporary file, then rename).
void write_dataset(const std::string& path, const Dataset& d);
// Throws std::runtime_error naming the file and the field or shape that is wrong. with_images
// false reads everything but /images (N, T, H, W, C are still set from its shape): for a dataset
// larger than memory, whose frames DatasetFrames (frame_source.hpp) reads a few at a time.
Dataset read_dataset(const std::string& path, bool with_images = true);
// The shape [N, T, H, W, C] of an open dataset's /images, after checking its format and that the
// frames are uint8 (the checks read_dataset makes of the frames); throws naming `path`.
h5::Shape dataset_frames_shape(const H5::H5File& f, const std::string& path);

// Writes a dataset a few sequences at a time, for more frames than memory holds (simulate
// --sequences): the layout of write_dataset (/images chunked by sequence, gzip), into a temporary
// file that finish() renames over `path`; destroyed before finish(), it leaves `path` untouched.
class DatasetWriter {
 public:
  // `header` gives N, T, H, W, C, D and the root attributes (kind, dt, seed, config).
  DatasetWriter(const std::string& path, const Dataset& header);
  // Sequences [n0, n0 + part.N) from `part`, which has the header's T, H, W, C and D.
  void write(int n0, const Dataset& part);
  // The labels (and an evaluation set's experiments) from `rest`; throws unless every sequence was
  // written.
  void finish(const Dataset& rest);

 private:
  AtomicFile file_;
  H5::H5File h5_;
  Dataset header_;
  long written_ = 0;
};

}  // namespace cslens
