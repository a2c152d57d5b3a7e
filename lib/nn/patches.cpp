// im2col / col2im: see patches.hpp for the layout.
#include "nn/patches.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace cslens::nn {

void PatchGeometry::validate(const std::string& who) const {
  auto need = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(who + ": " + what);
  };
  need(height > 0 && width > 0 && channels > 0, "image height, width and channels must be positive");
  need(kernel > 0, "kernel must be positive");
  need(stride > 0, "stride must be positive");
  need(padding >= 0 && padding < kernel, "padding must be in [0, kernel)");
  need(height + 2 * padding >= kernel && width + 2 * padding >= kernel,
       "kernel " + std::to_string(kernel) + " does not fit the padded image " + std::to_string(height) +
           "x" + std::to_string(width));
}

int images_per_chunk(long values_per_image, int batch) {
  const long budget = 1L << 16;  // values: 256 KB in float, a quarter of a Zen 5 core's L2
  return int(std::clamp<long>(budget / std::max(1L, values_per_image), 1, std::max(1, batch)));
}

// A copy of `bytes`; the whole row of the first convolution's patch (4 columns of 3 channels) with a
// copy of constant size, which the compiler inlines, instead of a call of memcpy per row.
inline void copy_run(const void* src, size_t bytes, void* dst) {
  if (bytes == 12 * sizeof(float)) std::memcpy(dst, src, 12 * sizeof(float));
  else std::memcpy(dst, src, bytes);
}

// Fast path: for each patch row i and column j, one run of C contiguous channels is copied
// (channels are last in both x and cols), and out-of-image runs are zero-filled.
template <class Scalar>
void im2col(const PatchGeometry& g, int batch, const Scalar* x, Scalar* cols) {
  const int H = g.height, W = g.width, C = g.channels, k = g.kernel, s = g.stride, p = g.padding;
  const int Ho = g.out_height(), Wo = g.out_width();
  const long K = g.patch_size();
  const size_t run = sizeof(Scalar) * C;
  for (int b = 0; b < batch; ++b) {
    const Scalar* xb = x + long(b) * H * W * C;  // (H, W, C)
    for (int oh = 0; oh < Ho; ++oh) {
      for (int ow = 0; ow < Wo; ++ow) {
        Scalar* col = cols + ((long(b) * Ho + oh) * Wo + ow) * K;  // (k, k, C)
        for (int i = 0; i < k; ++i) {
          const int ih = oh * s - p + i;
          Scalar* row = col + long(i) * k * C;
          if (ih < 0 || ih >= H) {
            std::memset(row, 0, run * k);
            continue;
          }
          const int iw0 = ow * s - p;
          // j in [jlo, jhi) lands inside the image
          const int jlo = std::max(0, -iw0), jhi = std::min(k, W - iw0);
          if (jlo > 0) std::memset(row, 0, run * jlo);
          if (jhi > jlo) copy_run(xb + (long(ih) * W + iw0 + jlo) * C, run * (jhi - jlo), row + long(jlo) * C);
          if (jhi < k) std::memset(row + long(std::max(jhi, 0)) * C, 0, run * (k - std::max(jhi, 0)));
        }
      }
    }
  }
}

// dst += src over n values (the image and the patch matrix never overlap); the first convolution's
// whole patch row (4 columns of 3 channels) with a loop of constant length, which the compiler unrolls.
template <class Scalar>
inline void add_run(const Scalar* __restrict src, long n, Scalar* __restrict dst) {
  if (n == 12)
    for (long e = 0; e < 12; ++e) dst[e] += src[e];
  else
    for (long e = 0; e < n; ++e) dst[e] += src[e];
}

template <class Scalar>
void col2im(const PatchGeometry& g, int batch, const Scalar* cols, Scalar* x) {
  const int H = g.height, W = g.width, C = g.channels, k = g.kernel, s = g.stride, p = g.padding;
  const int Ho = g.out_height(), Wo = g.out_width();
  const long K = g.patch_size();
  for (int b = 0; b < batch; ++b) {
    Scalar* xb = x + long(b) * H * W * C;
    for (int oh = 0; oh < Ho; ++oh) {
      for (int ow = 0; ow < Wo; ++ow) {
        const Scalar* col = cols + ((long(b) * Ho + oh) * Wo + ow) * K;
        for (int i = 0; i < k; ++i) {
          const int ih = oh * s - p + i;
          if (ih < 0 || ih >= H) continue;
          const int iw0 = ow * s - p;
          const int jlo = std::max(0, -iw0), jhi = std::min(k, W - iw0);
          const Scalar* src = col + (long(i) * k + jlo) * C;
          Scalar* dst = xb + (long(ih) * W + iw0 + jlo) * C;
          const long n = long(jhi - jlo) * C;  // x[ih, iw0+j, c] += cols[(i, j, c), patch]
          add_run(src, n, dst);
        }
      }
    }
  }
}

// Reference: cols[(i*k + j)*C + c, (b*Ho + oh)*Wo + ow] = x[b, oh*s-p+i, ow*s-p+j, c] (0 outside).
template <class Scalar>
void im2col_naive(const PatchGeometry& g, int batch, const Scalar* x, Scalar* cols) {
  const int H = g.height, W = g.width, C = g.channels, k = g.kernel;
  const int Ho = g.out_height(), Wo = g.out_width();
  const long K = g.patch_size();
  for (int b = 0; b < batch; ++b)
    for (int oh = 0; oh < Ho; ++oh)
      for (int ow = 0; ow < Wo; ++ow)
        for (int i = 0; i < k; ++i)
          for (int j = 0; j < k; ++j)
            for (int c = 0; c < C; ++c) {
              const int ih = oh * g.stride - g.padding + i, iw = ow * g.stride - g.padding + j;
              const bool inside = ih >= 0 && ih < H && iw >= 0 && iw < W;
              cols[((long(b) * Ho + oh) * Wo + ow) * K + (long(i) * k + j) * C + c] =
                  inside ? x[((long(b) * H + ih) * W + iw) * C + c] : Scalar(0);
            }
}

template <class Scalar>
void col2im_naive(const PatchGeometry& g, int batch, const Scalar* cols, Scalar* x) {
  const int H = g.height, W = g.width, C = g.channels, k = g.kernel;
  const int Ho = g.out_height(), Wo = g.out_width();
  const long K = g.patch_size();
  for (int b = 0; b < batch; ++b)
    for (int oh = 0; oh < Ho; ++oh)
      for (int ow = 0; ow < Wo; ++ow)
        for (int i = 0; i < k; ++i)
          for (int j = 0; j < k; ++j)
            for (int c = 0; c < C; ++c) {
              const int ih = oh * g.stride - g.padding + i, iw = ow * g.stride - g.padding + j;
              if (ih >= 0 && ih < H && iw >= 0 && iw < W)
                x[((long(b) * H + ih) * W + iw) * C + c] +=
                    cols[((long(b) * Ho + oh) * Wo + ow) * K + (long(i) * k + j) * C + c];
            }
}

#define CSLENS_PATCHES(S)                                                   \
  template void im2col<S>(const PatchGeometry&, int, const S*, S*);        \
  template void col2im<S>(const PatchGeometry&, int, const S*, S*);        \
  template void im2col_naive<S>(const PatchGeometry&, int, const S*, S*);  \
  template void col2im_naive<S>(const PatchGeometry&, int, const S*, S*);
CSLENS_PATCHES(float)
CSLENS_PATCHES(double)
#undef CSLENS_PATCHES

}  // namespace cslens::nn
