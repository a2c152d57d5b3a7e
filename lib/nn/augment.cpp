#include "nn/augment.hpp"

#include <algorithm>
#include <cmath>

namespace cslens::nn {

double saturated_blend(const float* p) {
  const float mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
  const double sat = mx > 0 ? (mx - mn) / mx : 0.0;
  return std::clamp((sat - 0.25) / 0.2, 0.0, 1.0);
}

void object_weights(const float* rgb, long pixels, double lambda, float* weight) {
  for (long i = 0; i < pixels; ++i) {
    const float w = float(1.0 + lambda * saturated_blend(rgb + 3 * i));
    weight[3 * i] = weight[3 * i + 1] = weight[3 * i + 2] = w;
  }
}

void rotate_hue(float* rgb, long pixels, double theta) {
  const double c = std::cos(theta), s = std::sin(theta), k = 1.0 / std::sqrt(3.0), t = (1 - c) * k * k;
  // R = c I + s [k]x + (1 - c) k k'  with k = (1, 1, 1)/sqrt(3)
  const double R[3][3] = {{c + t, t - s * k, t + s * k}, {t + s * k, c + t, t - s * k}, {t - s * k, t + s * k, c + t}};
  for (long i = 0; i < pixels; ++i) {
    float* p = rgb + 3 * i;
    const double w = saturated_blend(p);
    if (w == 0) continue;
    double q[3];
    for (int r = 0; r < 3; ++r) q[r] = R[r][0] * p[0] + R[r][1] * p[1] + R[r][2] * p[2];
    for (int r = 0; r < 3; ++r) p[r] = float(std::clamp((1 - w) * p[r] + w * q[r], 0.0, 1.0));
  }
}

}  // namespace cslens::nn
