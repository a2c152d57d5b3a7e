// Play episodes: the arm pushing and pulling tools and objects of random shape, size, colour and
// placement, recorded only as frames for the CAE (domain randomisation). The MTRNN never sees
// them; they teach the image code to carry a tool's length and head, an object's size and colour
// and its position as quantities, instead of a lookup of the two tools and five objects of the
// 36 training tasks, so that an unknown tool or object is still compressed faithfully.
//
// Episode e draws everything from mt19937_64(seed * 0x9E3779B97F4A7C15 + e), independent of the
// thread count:
//   tool    stick or rake (even odds); handle length U(0.26, 0.37) m; half width U(0.006, 0.011);
//           rake head half width U(0.04, 0.09), half height U(0.02, 0.04), drop U(0.02, 0.04)
//   object  box (sides U(0.035, 0.065) m, height U(0.03, 0.12)), cylinder (radius U(0.018,
//           0.032), height U(0.03, 0.12)) or sphere (radius U(0.018, 0.032)); mass 0.1 kg
//   colour  hue U(0, 360), saturation U(0.55, 0.95), value U(0.55, 0.95), for tool and object
//   action  one of the config's actions; placement offset U(-0.03, 0.03) m in x and y
// An episode that cannot be planned or is too long for the recording is drawn again (e + N, ...).
// Kept frames: t = 0, stride, 2 stride, ... (the sequence length is T / stride, dt * stride).
#pragma once
#include <cstdint>

#include "core/dataset.hpp"
#include "world/config.hpp"

namespace cslens::world {

struct PlaySpec {
  int episodes = 108;
  int frame_stride = 4;
  uint64_t seed = 0;
};

// A dataset of kind "play": labels name the drawn tool, object and action ("play rake 0.33 m").
// `count` >= 0 records only episodes [first, first + count) of the spec's, the same episodes as in
// the whole set (a dataset larger than memory is recorded and written a part at a time).
Dataset simulate_play(const WorldConfig& c, const PlaySpec& spec, int threads, int first = 0, int count = -1);

}  // namespace cslens::world
