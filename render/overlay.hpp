// Arm overlays: a scene (e.g. the arm's primitives at joint angles q) drawn semi-transparently over
// a camera frame. The scene is rendered twice, on black and on white, which recovers each pixel's
// coverage (alpha, antialiased edges included) and its colour:
//   alpha = 1 - (white - black) / 255,   colour = black / alpha        (per pixel, channel mean)
// and composited:  out = (1 - opacity alpha) base + opacity alpha colour.
//
// Dimension legend: H x W = overlay size (the base frame is upscaled to it, nearest neighbour).
#pragma once
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "render/palette.hpp"
#include "render/renderer.hpp"

namespace cslens::render {

struct Matte {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // (H, W, 3) colour where covered
  std::vector<float> alpha;  // (H, W) coverage in [0, 1]
  float at(int row, int col) const { return alpha[size_t(row) * width + col]; }
};

// Renders `scene` from `camera` at the renderer's size, on black and on white.
Matte render_matte(Renderer& renderer, const Scene& scene, const Camera& camera);

// Composites the matte over `base_bgr` (any size; upscaled to the matte's size with nearest
// neighbour, so its pixels stay honest). `opacity` in [0, 1]; `tint` (optional, alpha-weighted)
// recolours the matte so the overlay reads apart from the frame. Returns a BGR image (H, W).
cv::Mat overlay(const cv::Mat& base_bgr, const Matte& matte, double opacity, const Rgb* tint = nullptr);

}  // namespace cslens::render
