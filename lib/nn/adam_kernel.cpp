#include "nn/adam_kernel.hpp"

#include <cmath>
#include <limits>

namespace cslens::nn {

bool adam_update(const AdamConstants& s, float* x, const float* g, float* m, float* v, long i0, long i1) {
  float* __restrict p = x;
  float* __restrict mm = m;
  float* __restrict vv = v;
  const float* __restrict d = g;
  const float b1 = s.b1, b2 = s.b2, step = s.step, inv_sqrt_c2 = s.inv_sqrt_c2, e = s.e;
  int bad = 0;  // an int, not a bool: the compiler vectorises an OR of ints
  for (long i = i0; i < i1; ++i) {  // the loop of Adam<float>::update, term for term
    bad |= int(!(std::fabs(d[i]) <= std::numeric_limits<float>::max()));  // NaN and infinities
    mm[i] = b1 * mm[i] + (1.0f - b1) * d[i];
    vv[i] = b2 * vv[i] + (1.0f - b2) * (d[i] * d[i]);
    p[i] -= step * mm[i] / (std::sqrt(vv[i]) * inv_sqrt_c2 + e);
  }
  return bad == 0;
}

}  // namespace cslens::nn
