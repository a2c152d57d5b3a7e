// The colours the render layer draws with: an RGB triple and the neutral inks of axes, grids and
// frame borders. Which label gets which colour is the callers' business (figures/palette.hpp).
#pragma once
#include "core/rgb.hpp"

namespace cslens::render {

using cslens::Rgb;

// Borders of Fig. 6: given frames (initial and goal) blue, predicted frames red.
inline constexpr Rgb kGivenBlue{0, 90, 230};
inline constexpr Rgb kPredictedRed{220, 30, 30};
inline constexpr Rgb kRecordedGrey{140, 140, 140};  // recorded (not predicted) frames
inline constexpr Rgb kInk{0, 0, 0};          // axes and text
inline constexpr Rgb kGridGrey{215, 215, 215};

}  // namespace cslens::render
