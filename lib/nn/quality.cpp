#include "nn/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace cslens::nn {

double mse_u8(const uint8_t* a, const uint8_t* b, long count) {
  double s = 0;
  for (long i = 0; i < count; ++i) {
    const double d = (double(a[i]) - double(b[i])) / 255.0;  // ((a - b) / 255)^2
    s += d * d;
  }
  return count > 0 ? s / double(count) : 0.0;
}

double psnr_from_mse(double mse) {
  return mse > 0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
}

Centroid colour_centroid(const uint8_t* frame, int H, int W, Rgb c, int tol) {
  Centroid r;
  double sx = 0, sy = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const uint8_t* p = frame + (long(y) * W + x) * 3;
      if (std::abs(p[0] - c[0]) <= tol && std::abs(p[1] - c[1]) <= tol && std::abs(p[2] - c[2]) <= tol) {
        ++r.pixels;
        sx += x;
        sy += y;
      }
    }
  if (r.pixels > 0) {
    r.x = sx / double(r.pixels);
    r.y = sy / double(r.pixels);
  }
  return r;
}

Centroid palette_centroid(const uint8_t* frame, int H, int W, const std::vector<Rgb>& palette, int target,
                          double tol, double min_brightness) {
  if (target < 0 || target >= int(palette.size()))
    throw std::invalid_argument("palette_centroid: target " + std::to_string(target) + " outside the palette");
  std::vector<std::array<double, 3>> chroma(palette.size());
  for (size_t k = 0; k < palette.size(); ++k) {
    const double s = std::max(1.0, double(palette[k][0]) + palette[k][1] + palette[k][2]);
    for (int c = 0; c < 3; ++c) chroma[k][c] = palette[k][c] / s;
  }
  const Rgb& t = palette[target];
  const double target_sum = double(t[0]) + t[1] + t[2];
  Centroid r;
  double sx = 0, sy = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const uint8_t* p = frame + (long(y) * W + x) * 3;
      const double s = double(p[0]) + p[1] + p[2];
      if (s < min_brightness * target_sum || s <= 0) continue;
      const double q[3] = {p[0] / s, p[1] / s, p[2] / s};  // chroma(p)
      int best = -1;
      double best_d = 1e9;
      for (size_t k = 0; k < palette.size(); ++k) {
        const double d = std::max({std::abs(q[0] - chroma[k][0]), std::abs(q[1] - chroma[k][1]),
                                   std::abs(q[2] - chroma[k][2])});
        if (d < best_d) { best_d = d; best = int(k); }
      }
      if (best == target && best_d <= tol) {
        ++r.pixels;
        sx += x;
        sy += y;
      }
    }
  if (r.pixels > 0) {
    r.x = sx / double(r.pixels);
    r.y = sy / double(r.pixels);
  }
  return r;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  if (v.size() % 2) return v[m];
  const double hi = v[m];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

}  // namespace cslens::nn
