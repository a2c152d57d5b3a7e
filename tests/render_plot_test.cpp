// render/: plots (PLplot), palette, image grids and text. Each plot writes a PNG of the requested
// size, not all one colour, and nothing touches the image border (no clipped legend or label).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <set>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "render/composite.hpp"
#include "render/frame_grid.hpp"
#include "figures/palette.hpp"
#include "render/palette.hpp"
#include "render/plot.hpp"
#include "render/png.hpp"
#include "render/text.hpp"
#include "temp_dir.hpp"

using namespace cslens::render;
using cslens::figures::colour;
using cslens::figures::joint_colour;
using cslens::figures::marker;
namespace fs = std::filesystem;

namespace {
fs::path tmp(const std::string& name) { return cslens_test::process_temp_dir("render-plot") / name; }

// PNG of w x h, more than one colour, white along all four borders.
void expect_good_plot(const fs::path& p, int w, int h) {
  ASSERT_TRUE(fs::exists(p)) << p;
  EXPECT_GT(fs::file_size(p), 1000u);
  cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, w);
  EXPECT_EQ(img.rows, h);
  double lo, hi;
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  cv::minMaxLoc(grey, &lo, &hi);
  EXPECT_LT(lo, 100) << "no dark pixels (axes, text) in " << p;
  EXPECT_EQ(grey.at<uchar>(0, 0), 255) << "background is not white";
  for (int x = 0; x < w; ++x) {
    EXPECT_GE(grey.at<uchar>(0, x), 250) << "top border touched at x " << x;
    EXPECT_GE(grey.at<uchar>(h - 1, x), 250) << "bottom border touched at x " << x;
  }
  for (int y = 0; y < h; ++y) {
    ASSERT_GE(grey.at<uchar>(y, 0), 250) << "left border touched at y " << y;
    ASSERT_GE(grey.at<uchar>(y, w - 1), 250) << "right border touched (clipped legend?) at y " << y;
  }
}

Figure line_figure() {
  Panel p;
  p.xlabel = "time step", p.ylabel = "value #1";
  for (int s = 0; s < 3; ++s) {
    Series ser;
    for (int i = 0; i < 50; ++i) ser.x.push_back(i), ser.y.push_back(std::sin(0.1 * i + s));
    ser.colour = joint_colour(s), ser.label = "a rather long legend entry number " + std::to_string(s);
    ser.line = s == 0 ? LineStyle::Dotted : LineStyle::Solid;
    ser.marker = s == 2 ? "●" : "";
    p.series.push_back(ser);
  }
  Figure f;
  f.width = 900, f.height = 500, f.title = "Lines";
  f.panels = {p};
  return f;
}
}  // namespace

TEST(Plot, LinePlotWritesPngOfRequestedSizeWithUnclippedLegend) {
  const auto p = tmp("lines.png");
  draw(line_figure(), p.string());
  expect_good_plot(p, 900, 500);
}

TEST(Plot, SvgAndPdfAreWritten) {
  for (const char* ext : {".svg", ".pdf"}) {
    const auto p = tmp(std::string("lines") + ext);
    draw(line_figure(), p.string());
    EXPECT_GT(fs::file_size(p), 500u) << ext;
  }
}

TEST(Plot, ScatterThreeDAndBarsAndBottomLegend) {
  Panel p3;
  p3.kind = PanelKind::XYZ;
  p3.xlabel = "PC1 (40.0 %)", p3.ylabel = "PC4 (5.0 %)", p3.zlabel = "PC6 (1.0 %)";
  for (int g = 0; g < 2; ++g) {
    Series s;
    for (int i = 0; i < 8; ++i) s.x.push_back(g + 0.1 * i), s.y.push_back(0.05 * i), s.z.push_back(-0.02 * i * g);
    s.colour = colour("action", g ? "pull high" : "pull low"), s.marker = marker("tool", g ? "rake" : "stick");
    s.line = LineStyle::None, s.label = g ? "pull high, rake" : "pull low, stick", s.drop_lines = true;
    p3.series.push_back(s);
  }
  Panel pb;
  pb.kind = PanelKind::Bars;
  pb.bars.categories = {"tool", "object", "action"};
  pb.bars.segments = {{"silhouette", colour("action", "pull low"), {0.5, -0.1, 0.9}, ""},
                      {"accuracy", colour("action", "push low"), {1.0, 0.2, 1.0}, ""}};
  pb.bars.value_labels = true;
  Figure f;
  f.cols = 2, f.width = 1200, f.height = 560, f.legend = LegendPlace::Bottom;
  f.panels = {p3, pb};
  const auto p = tmp("mixed.png");
  draw(f, p.string());
  expect_good_plot(p, 1200, 560);
}

TEST(Plot, BadInputIsRefused) {
  Figure f = line_figure();
  EXPECT_THROW(draw(f, tmp("x.jpg").string()), std::invalid_argument);
  f.panels[0].series[0].y.pop_back();
  EXPECT_THROW(draw(f, tmp("x.png").string()), std::invalid_argument);
  Figure g = line_figure();
  g.width = 10;
  EXPECT_THROW(draw(g, tmp("x.png").string()), std::invalid_argument);
  Figure h = line_figure();
  h.panels.push_back(h.panels[0]);  // 2 panels in a 1 x 1 grid
  EXPECT_THROW(draw(h, tmp("x.png").string()), std::invalid_argument);
}

TEST(Palette, StableAndDistinctWithinEachFactor) {
  EXPECT_EQ(colour("action", "pull low"), colour("action", "pull low"));
  EXPECT_EQ(colour("object", "some new object"), colour("object", "some new object"));
  const std::vector<std::pair<std::string, std::vector<std::string>>> factors{
      {"tool", {"rake", "stick", "unknown rake"}},
      {"action", {"pull low", "pull high", "push low", "push high"}},
      {"object", {"ball", "tall box", "short box", "tall cylinder", "short cylinder", "box X", "box Y"}},
      {"effect", {"slides toward", "slides sideways", "rolls", "falls over", "does not move"}}};
  std::set<int> all;
  size_t n = 0;
  for (auto& [f, labels] : factors) {
    std::set<int> seen;
    for (auto& l : labels) {
      Rgb c = colour(f, l);
      seen.insert((c.r << 16) | (c.g << 8) | c.b), all.insert((c.r << 16) | (c.g << 8) | c.b), ++n;
    }
    EXPECT_EQ(seen.size(), labels.size()) << f;
  }
  EXPECT_GE(all.size(), n - 2) << "few colours shared across factors (charts mix factors)";
  EXPECT_NE(marker("tool", "rake"), marker("tool", "stick"));
}

TEST(FrameGrid, SizeBordersAndHonestPixels) {
  const int W = 8, H = 6, scale = 4;
  std::vector<uint8_t> rgb(W * H * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 7);
  const cv::Mat f = to_bgr(rgb.data(), W, H, scale);
  std::vector<GridRow> rows(3);
  for (auto& r : rows) {
    r.label = "row";
    r.cells = {{f, true, kGivenBlue, "t = 0"}, {f, true, kPredictedRed, "t = 5"}, {f, true, kPredictedRed, ""},
               {f, true, kGivenBlue, "goal"}};
  }
  GridStyle st;
  st.border_px = 3;
  GridGeometry geo;
  const cv::Mat img = frame_grid(rows, st, &geo);
  ASSERT_EQ(geo.cells.size(), 3u);
  for (size_t r = 0; r < 3; ++r) {
    ASSERT_EQ(geo.cells[r].size(), 4u);
    for (size_t c = 0; c < 4; ++c) {
      const cv::Rect fr = geo.cells[r][c];
      EXPECT_EQ(fr.width, W * scale);
      EXPECT_EQ(fr.height, H * scale);
      // The frame's pixels are the upscaled source exactly; the ring outside is the border colour.
      EXPECT_EQ(cv::norm(img(fr), f, cv::NORM_INF), 0.0);
      const Rgb want = (c == 0 || c == 3) ? kGivenBlue : kPredictedRed;
      for (cv::Point p : {cv::Point(fr.x - 1, fr.y - 1), cv::Point(fr.x + fr.width, fr.y + fr.height / 2),
                          cv::Point(fr.x + fr.width / 2, fr.y + fr.height + 2)}) {
        const cv::Vec3b px = img.at<cv::Vec3b>(p);
        EXPECT_EQ(px, cv::Vec3b(want.b, want.g, want.r)) << "row " << r << " col " << c;
      }
    }
    // Columns in order, the same pitch.
    EXPECT_EQ(geo.cells[r][1].x - geo.cells[r][0].x, geo.cells[r][2].x - geo.cells[r][1].x);
  }
  EXPECT_GT(img.cols, 4 * (W * scale + 2 * 3));
  EXPECT_THROW(frame_grid({}, st), std::invalid_argument);
}

TEST(Text, DrawsDarkPixelsWhereAsked) {
  cv::Mat img(60, 300, CV_8UC3, cv::Scalar(255, 255, 255));
  draw_text(img, {{"Given frames ★", 10, 30, 20, 0}});
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  double lo;
  cv::minMaxLoc(grey(cv::Rect(0, 0, 150, 60)), &lo);
  EXPECT_LT(lo, 80);
  cv::minMaxLoc(grey(cv::Rect(0, 50, 300, 10)), &lo);
  EXPECT_GT(lo, 200) << "text drawn far below its middle line";
}

// libpng's PNG against OpenCV's decoder (the library the figures were written with before): grey,
// BGR, BGRA and a non-contiguous view come back pixel for pixel; another type is refused by name,
// and write_png leaves no file behind when it cannot write.
TEST(Png, DecodesToTheSamePixelsAndRefusesOtherTypes) {
  cv::RNG rng(5);
  for (int type : {CV_8UC1, CV_8UC3, CV_8UC4}) {
    cv::Mat img(37, 53, type);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);
    const std::vector<uint8_t> png = encode_png(img);
    const cv::Mat back = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(back.type(), type);
    EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0) << "type " << type;
  }
  cv::Mat big(40, 60, CV_8UC3);
  rng.fill(big, cv::RNG::UNIFORM, 0, 256);
  const cv::Mat view = big(cv::Rect(7, 3, 31, 20));
  ASSERT_FALSE(view.isContinuous());
  write_png(tmp("view.png").string(), view);
  EXPECT_EQ(cv::norm(cv::imread(tmp("view.png").string(), cv::IMREAD_UNCHANGED), view, cv::NORM_INF), 0);
  try {
    encode_png(cv::Mat(4, 4, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5)));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 channels"), std::string::npos) << e.what();
  }
  std::FILE* f = std::fopen(tmp("a-file").c_str(), "w");  // a file where the folder should be
  ASSERT_TRUE(f);
  std::fclose(f);
  EXPECT_THROW(write_png((tmp("a-file") / "x.png").string(), big), std::exception);
  EXPECT_TRUE(fs::is_regular_file(tmp("a-file")));
  EXPECT_EQ(fs::file_size(tmp("a-file")), 0u);
}
