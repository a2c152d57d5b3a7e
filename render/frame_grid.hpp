// Image grids (the paper's Fig. 6): rows of frames with a label column, column titles, a caption
// under each frame and an optional coloured border AROUND each frame (never over its pixels).
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/palette.hpp"

namespace cslens::render {

struct GridCell {
  cv::Mat image;           // BGR CV_8UC3, already at display size; empty = blank cell
  bool bordered = false;
  Rgb border = kGivenBlue;
  std::string caption;     // under the frame, e.g. "t = 40"
};

struct GridRow {
  std::string label;       // left of the row; '\n' separates lines
  std::vector<GridCell> cells;
};

struct GridStyle {
  int border_px = 5;       // border ring width, outside the frame
  int gap_px = 12;         // between cells (borders included)
  double text_px = 18;     // text height
  std::string title;       // above everything
  std::vector<std::string> column_titles;
  std::vector<std::string> footnotes;  // one line each, under the grid (legend of the borders)
};

// Where each frame's pixels went: cells[r][c] is the frame's rectangle (border outside it).
struct GridGeometry {
  std::vector<std::vector<cv::Rect>> cells;
};

// Throws std::invalid_argument when there are no rows or the non-empty frames differ in size.
cv::Mat frame_grid(const std::vector<GridRow>& rows, const GridStyle& style, GridGeometry* geometry = nullptr);

}  // namespace cslens::render
