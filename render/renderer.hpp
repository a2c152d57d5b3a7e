// Off-screen renderer: an OSMesa context (Mesa's software rasteriser) drawing a Scene with the
// fixed-function pipeline, one directional light, and reading back RGB rows top-first.
// One Renderer per thread; each owns its context and is made current on every render() call.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "render/scene.hpp"

namespace cslens::render {

struct Image {  // row-major RGB, row 0 at the top
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // (height, width, 3)
};

class Renderer {
 public:
  // `supersample` renders at k x k the size and averages down (antialiasing); 1 = off.
  Renderer(int width, int height, int supersample = 1);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  Eigen::Vector3f background{0.92f, 0.92f, 0.92f};

  // Draws `scene` from `camera` into `rgb_out` (height x width x 3 bytes, row 0 at the top).
  void render(const Scene& scene, const Camera& camera, uint8_t* rgb_out);
  Image render(const Scene& scene, const Camera& camera);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_, ss_;
};

}  // namespace cslens::render
