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

std::vector<Centroid> palette_centroids(const uint8_t* frame, int H, int W, const std::vector<Rgb>& palette,
                                        double tol, double min_brightness) {
  std::vector<std::array<double, 3>> chroma(palette.size());
  std::vector<double> sum(palette.size());
  for (size_t k = 0; k < palette.size(); ++k) {
    sum[k] = double(palette[k][0]) + palette[k][1] + palette[k][2];
    const double s = std::max(1.0, sum[k]);
    for (int c = 0; c < 3; ++c) chroma[k][c] = palette[k][c] / s;
  }
  std::vector<Centroid> r(palette.size());
  std::vector<double> sx(palette.size(), 0.0), sy(palette.size(), 0.0);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const uint8_t* p = frame + (long(y) * W + x) * 3;
      const double s = double(p[0]) + p[1] + p[2];
      if (s <= 0) continue;
      const double q[3] = {p[0] / s, p[1] / s, p[2] / s};  // chroma(p)
      int best = -1;
      double best_d = 1e9;
      for (size_t k = 0; k < palette.size(); ++k) {
        const double d = std::max({std::abs(q[0] - chroma[k][0]), std::abs(q[1] - chroma[k][1]),
                                   std::abs(q[2] - chroma[k][2])});
        if (d < best_d) { best_d = d; best = int(k); }
      }
      if (best < 0 || best_d > tol || s < min_brightness * sum[best]) continue;
      ++r[best].pixels;
      sx[best] += x;
      sy[best] += y;
    }
  for (size_t k = 0; k < palette.size(); ++k)
    if (r[k].pixels > 0) {
      r[k].x = sx[k] / double(r[k].pixels);
      r[k].y = sy[k] / double(r[k].pixels);
    }
  return r;
}

Centroid palette_centroid(const uint8_t* frame, int H, int W, const std::vector<Rgb>& palette, int target,
                          double tol, double min_brightness) {
  if (target < 0 || target >= int(palette.size()))
    throw std::invalid_argument("palette_centroid: target " + std::to_string(target) + " outside the palette");
  return palette_centroids(frame, H, W, palette, tol, min_brightness)[target];
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  if (v.size() % 2) return v[m];
  const double hi = v[m];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}

namespace {

// Mean colour of frame within 1.5 px of (cx, cy).
Rgb colour_around(const uint8_t* frame, int H, int W, double cx, double cy) {
  double sum[3] = {0, 0, 0};
  int count = 0;
  for (int y = std::max(0, int(cy) - 2); y <= std::min(H - 1, int(cy) + 2); ++y)
    for (int x = std::max(0, int(cx) - 2); x <= std::min(W - 1, int(cx) + 2); ++x) {
      if (std::hypot(x - cx, y - cy) > 1.5) continue;
      for (int c = 0; c < 3; ++c) sum[c] += frame[(long(y) * W + x) * 3 + c];
      ++count;
    }
  Rgb out{0, 0, 0};
  for (int c = 0; c < 3; ++c) out[c] = uint8_t(std::lround(count ? sum[c] / count : 0));
  return out;
}

}  // namespace

std::vector<double> object_centroid_shifts(const uint8_t* recorded, const uint8_t* other, int K, int H, int W,
                                           const std::vector<std::vector<Rgb>>& scenes, long min_pixels,
                                           const uint8_t* colour_from) {
  if (long(scenes.size()) != K) throw std::invalid_argument("object_centroid_shifts: one scene per frame pair");
  std::vector<double> out;
  const long fs = long(H) * W * 3;
  for (long k = 0; k < K; ++k) {
    std::vector<Rgb> scene = scenes[size_t(k)];
    if (scene.size() < 3) { out.push_back(NAN); continue; }  // no object colour known
    const Centroid a = palette_centroid(recorded + k * fs, H, W, scene, 2);
    if (a.pixels < min_pixels) { out.push_back(NAN); continue; }
    if (colour_from) scene[2] = colour_around(colour_from + k * fs, H, W, a.x, a.y);
    const Centroid b = palette_centroid(other + k * fs, H, W, scene, 2);
    out.push_back(b.pixels == 0 ? INFINITY : std::hypot(a.x - b.x, a.y - b.y));
  }
  return out;
}

}  // namespace cslens::nn
