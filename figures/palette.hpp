// One palette for every figure: a label has the same colour (and a tool the same marker) wherever
// it appears. Colours are the colour-blind-safe sets of Okabe & Ito (2008) and Paul Tol (2021).
// The figures know the world's labels; the render layer only draws the colours it is handed.
//
// colour(factor, label): fixed entries for the paper's labels (tool, object, action, effect,
// experiment, joint); any other label gets a colour from a stable hash of its text, so reruns and
// other figures agree. marker(factor, label): a Unicode glyph drawn by the plot module.
#pragma once
#include <string>

#include "render/palette.hpp"

namespace cslens::figures {

render::Rgb colour(const std::string& factor, const std::string& label);
render::Rgb joint_colour(int joint);  // joint 0..5 (any index wraps)
std::string marker(const std::string& factor, const std::string& label);

}  // namespace cslens::figures
