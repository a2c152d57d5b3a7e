#include "nn/augment.hpp"

#include <algorithm>
#include <cmath>

namespace cslens::nn {

void rotate_hue(float* rgb, long pixels, double theta) {
  const double c = std::cos(theta), s = std::sin(theta), k = 1.0 / std::sqrt(3.0), t = (1 - c) * k * k;
  // R = c I + s [k]x + (1 - c) k k'  with k = (1, 1, 1)/sqrt(3)
  const double R[3][3] = {{c + t, t - s * k, t + s * k}, {t + s * k, c + t, t - s * k}, {t - s * k, t + s * k, c + t}};
  for (long i = 0; i < pixels; ++i) {
    float* p = rgb + 3 * i;
    const float mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
    const double sat = mx > 0 ? (mx - mn) / mx : 0.0;
    const double w = std::clamp((sat - 0.25) / 0.2, 0.0, 1.0);
    if (w == 0) continue;
    double q[3];
    for (int r = 0; r < 3; ++r) q[r] = R[r][0] * p[0] + R[r][1] * p[1] + R[r][2] * p[2];
    for (int r = 0; r < 3; ++r) p[r] = float(std::clamp((1 - w) * p[r] + w * q[r], 0.0, 1.0));
  }
}

}  // namespace cslens::nn
