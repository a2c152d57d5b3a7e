// EIPL's dataset layout (the Ogata laboratory's "Embodied Intelligence with Deep Predictive Learning"
// library), as its tutorials write and load it:
//   DIR/joint_bounds.npy   float32 [2, D]: row 0 the per-joint minimum, row 1 the maximum, over every
//                          step of the train and test sequences (EIPL's calc_minmax)
//   DIR/train/images.npy   uint8 [N, T, H, W, C] RGB, DIR/train/joints.npy float32 [N, T, D] radians
//   DIR/test/...           held-out recordings of the trained tasks (what early stopping may select on)
//   DIR/eval/...           the evaluation set (unknown tool and objects): never for model selection
//   DIR/meta.json          image size, channel order, joint names and units, T, dt, split sizes
//   DIR/labels.csv         split,index,name,tool,object,action,effect: one row per sequence
#pragma once
#include <string>
#include <vector>

#include "core/dataset.hpp"

namespace cslens {

struct EiplSplit {
  std::string name;  // "train", "test", "eval"
  const Dataset* data = nullptr;
};

// (2, D) over all sequences and steps of `sets`, as EIPL's calc_minmax over their concatenation.
std::vector<float> eipl_joint_bounds(const std::vector<const Dataset*>& sets);

// Writes the layout; `joint_names` (D) go into meta.json. Every file is atomic.
void write_eipl(const std::string& dir, const std::vector<EiplSplit>& splits, const std::vector<std::string>& joint_names);

}  // namespace cslens
