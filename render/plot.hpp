// Plots with PLplot (cairo devices: PNG, SVG, PDF), white background, antialiased. A Figure is a
// grid of panels (2-D lines/markers, 3-D scatter, or bar charts) with one shared legend that gets
// its own strip beside the panels, so that it never covers data and is never clipped.
//
// render/ knows nothing of the models: callers hand it numbers, labels and colours (palette.hpp).
// Text is plain UTF-8; PLplot's escape character '#' is escaped here, so labels print verbatim.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "render/palette.hpp"

namespace cslens::render {

enum class LineStyle { None, Solid, Dotted, Dashed };

struct Series {
  std::string label;             // legend entry; "" = not in the legend
  std::vector<double> x, y, z;   // (n) each; z only on 3-D panels
  Rgb colour;
  LineStyle line = LineStyle::Solid;
  std::string marker;            // Unicode glyph ("●"), "" = none
  double line_width = 2.0;       // points
  double marker_scale = 1.0;     // relative to the text height
  bool drop_lines = false;       // 3-D: a thin line from each point down to the floor of the box
};

struct BarSegment {             // one colour of a bar chart, one value per category
  std::string label;
  Rgb colour;
  std::vector<double> values;   // (K)
  std::string inner_label;      // written inside stacked segments ("" = label)
};

struct Bars {
  std::vector<std::string> categories;  // (K) along x
  std::vector<BarSegment> segments;     // stacked (in order, bottom up) or side by side
  bool stacked = false;
  bool value_labels = false;            // write each bar's value (or segment label) on it
};

struct Range {
  double lo = std::numeric_limits<double>::quiet_NaN(), hi = std::numeric_limits<double>::quiet_NaN();
  bool set() const { return lo == lo && hi == hi; }
};

enum class PanelKind { XY, XYZ, Bars };

struct Panel {
  PanelKind kind = PanelKind::XY;
  std::string title, xlabel, ylabel, zlabel;
  Range x, y, z;                 // unset = data range with a 5 % margin
  std::vector<Series> series;
  Bars bars;
  double altitude = 28, azimuth = 35;  // 3-D view (degrees)
  bool grid = true;
};

enum class LegendPlace { None, Right, Bottom };

struct Figure {
  int width = 1200, height = 800;  // pixels (PNG) or points (SVG, PDF)
  std::string title;
  int rows = 1, cols = 1;          // panels fill the grid row by row
  std::vector<Panel> panels;
  LegendPlace legend = LegendPlace::Right;
  std::string legend_title;
  double font_scale = 1.0;
};

// Writes `fig` to `path` (.png, .svg or .pdf, by extension) atomically. Throws
// std::invalid_argument for an empty or malformed figure (sizes, series lengths, too many panels)
// and std::runtime_error when the file cannot be written.
void draw(const Figure& fig, const std::string& path);

}  // namespace cslens::render
