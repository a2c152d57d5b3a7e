// One palette for every figure: a label has the same colour (and a tool the same marker) wherever
// it appears. Colours are the colour-blind-safe sets of Okabe & Ito (2008) and Paul Tol (2021).
//
// colour(factor, label): fixed entries for the paper's labels (tool, object, action, effect,
// experiment, joint); any other label gets a colour from a stable hash of its text, so reruns and
// other figures agree. marker(factor, label): a Unicode glyph drawn by the plot module.
#pragma once
#include <string>

namespace cslens::render {

struct Rgb {
  unsigned char r = 0, g = 0, b = 0;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

Rgb colour(const std::string& factor, const std::string& label);
Rgb joint_colour(int joint);  // joint 0..5 (any index wraps)
std::string marker(const std::string& factor, const std::string& label);

// Borders of Fig. 6: given frames (initial and goal) blue, predicted frames red.
inline constexpr Rgb kGivenBlue{0, 90, 230};
inline constexpr Rgb kPredictedRed{220, 30, 30};
inline constexpr Rgb kRecordedGrey{140, 140, 140};  // recorded (not predicted) frames
inline constexpr Rgb kInk{0, 0, 0};          // axes and text
inline constexpr Rgb kGridGrey{215, 215, 215};

}  // namespace cslens::render
