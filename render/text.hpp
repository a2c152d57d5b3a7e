// Antialiased text on images, drawn by PLplot's cairo memory device over the pixels already there,
// so that image grids use the same font (DejaVu Sans via fontconfig) as the plots.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/palette.hpp"

namespace cslens::render {

struct TextItem {
  std::string text;          // UTF-8, printed verbatim
  double x = 0, y = 0;       // pixels: x right, y down; y is the vertical middle of the text
  double height_px = 16;     // text height
  double justify = 0;        // 0 = x is the left end, 0.5 = centre, 1 = right end
  double angle_deg = 0;      // counter-clockwise
  Rgb colour = kInk;
};

// Draws every item onto `bgr` (CV_8UC3) in place. Throws std::invalid_argument for another type.
void draw_text(cv::Mat& bgr, const std::vector<TextItem>& items);

// Approximate width in pixels of `text` at `height_px` (DejaVu Sans average advance), for layout.
double text_width(const std::string& text, double height_px);

}  // namespace cslens::render
