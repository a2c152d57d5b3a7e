#include "render/text.hpp"

#include <plstream.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cslens::render {
namespace {
constexpr double kPxPerMm = 72.0 / 25.4;  // the cairo devices' resolution
}

double text_width(const std::string& text, double height_px) {
  size_t n = 0;
  for (unsigned char c : text) n += (c & 0xC0) != 0x80;
  return 0.72 * height_px * double(n);
}

void draw_text(cv::Mat& bgr, const std::vector<TextItem>& items) {
  if (bgr.type() != CV_8UC3 || bgr.empty()) throw std::invalid_argument("draw_text: expected a non-empty CV_8UC3 image");
  if (items.empty()) return;
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);  // continuous (H, W, 3)
  {
    auto pp = std::make_unique<plstream>();
    plstream& p = *pp;
    p.sdev("memcairo");
    p.smem(rgb.cols, rgb.rows, rgb.data);
    p.scmap0n(16);
    p.init();
    p.adv(0);
    p.vpor(0, 1, 0, 1);
    p.wind(0, rgb.cols, rgb.rows, 0);  // pixel coordinates, y down
    for (const auto& it : items) {
      std::string t;
      for (char c : it.text) t += (c == '#') ? std::string("##") : std::string(1, c);
      p.scol0(2, it.colour.r, it.colour.g, it.colour.b);
      p.col0(2);
      p.schr(it.height_px / kPxPerMm, 1.0);
      const double a = it.angle_deg * M_PI / 180.0;
      // World y points down, so a counter-clockwise direction has a negative y component.
      p.ptex(it.x, it.y, std::cos(a), -std::sin(a), it.justify, t.c_str());
    }
  }
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
}

}  // namespace cslens::render
