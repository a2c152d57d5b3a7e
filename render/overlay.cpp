#include "render/overlay.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cslens::render {

Matte render_matte(Renderer& r, const Scene& scene, const Camera& camera) {
  Matte m;
  m.width = r.width(), m.height = r.height();
  const size_t n = size_t(m.width) * m.height;
  const Eigen::Vector3f keep = r.background;
  std::vector<uint8_t> black(n * 3), white(n * 3);
  r.background = Eigen::Vector3f::Zero();
  r.render(scene, camera, black.data());
  r.background = Eigen::Vector3f::Ones();
  r.render(scene, camera, white.data());
  r.background = keep;
  m.rgb.assign(n * 3, 0);
  m.alpha.assign(n, 0.f);
  for (size_t i = 0; i < n; ++i) {
    // alpha = 1 - (white - black) / 255, averaged over the channels
    float d = 0;
    for (int c = 0; c < 3; ++c) d += float(white[3 * i + c]) - float(black[3 * i + c]);
    const float a = std::clamp(1.f - d / (3.f * 255.f), 0.f, 1.f);
    m.alpha[i] = a;
    if (a > 1e-3f)
      for (int c = 0; c < 3; ++c) m.rgb[3 * i + c] = uint8_t(std::min(255.f, black[3 * i + c] / a + 0.5f));
  }
  return m;
}

cv::Mat overlay(const cv::Mat& base_bgr, const Matte& m, double opacity, const Rgb* tint) {
  if (base_bgr.type() != CV_8UC3 || base_bgr.empty())
    throw std::invalid_argument("overlay: the base frame must be a non-empty 8-bit BGR image");
  if (!(opacity >= 0 && opacity <= 1)) throw std::invalid_argument("overlay: opacity must lie in [0, 1]");
  cv::Mat out;
  cv::resize(base_bgr, out, cv::Size(m.width, m.height), 0, 0, cv::INTER_NEAREST);
  for (int y = 0; y < m.height; ++y) {
    auto* row = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < m.width; ++x) {
      const size_t i = size_t(y) * m.width + x;
      const float a = float(opacity) * m.alpha[i];
      if (a <= 0) continue;
      float src[3] = {float(m.rgb[3 * i + 2]), float(m.rgb[3 * i + 1]), float(m.rgb[3 * i])};  // BGR
      if (tint) {  // keep the shading (luminance) of the render, take the hue of the tint
        const float lum = (src[0] + src[1] + src[2]) / (3.f * 255.f);
        const float t[3] = {float(tint->b), float(tint->g), float(tint->r)};
        for (int c = 0; c < 3; ++c) src[c] = std::min(255.f, t[c] * (0.35f + 0.9f * lum));
      }
      // out = (1 - a) base + a colour
      for (int c = 0; c < 3; ++c) row[x][c] = uint8_t(std::clamp((1.f - a) * row[x][c] + a * src[c] + 0.5f, 0.f, 255.f));
    }
  }
  return out;
}

}  // namespace cslens::render
