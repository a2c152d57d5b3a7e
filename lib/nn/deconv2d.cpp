#include "nn/deconv2d.hpp"

#include <stdexcept>

#include "nn/gemm.hpp"

namespace cslens::nn {

template <class Scalar>
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar>
using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

template <class Scalar>
Deconv2d<Scalar>::Deconv2d(Shape3 in, int cout, int kernel, int stride, int padding) : in_(in) {
  if (in.h <= 0 || in.w <= 0 || in.c <= 0) throw std::invalid_argument("Deconv2d: input shape must be positive");
  if (cout <= 0) throw std::invalid_argument("Deconv2d: out_channels must be positive");
  if (kernel <= 0 || stride <= 0 || padding < 0 || padding >= kernel)
    throw std::invalid_argument("Deconv2d: need kernel > 0, stride > 0, 0 <= padding < kernel");
  g_.height = (in.h - 1) * stride - 2 * padding + kernel;  // Ho = (H-1) s - 2p + k
  g_.width = (in.w - 1) * stride - 2 * padding + kernel;
  g_.channels = cout;
  g_.kernel = kernel;
  g_.stride = stride;
  g_.padding = padding;
  if (g_.height <= 0 || g_.width <= 0)
    throw std::invalid_argument("Deconv2d: output would be empty for input " + in.str());
  g_.validate("Deconv2d");
  if (g_.out_height() != in.h || g_.out_width() != in.w)
    throw std::logic_error("Deconv2d: output geometry does not invert to the input grid");
}

template <class Scalar>
std::vector<ParamView> Deconv2d<Scalar>::params() const {
  const long K = g_.patch_size();
  return {{"weight", 0, {in_.c, g_.kernel, g_.kernel, g_.channels}}, {"bias", K * in_.c, {g_.channels}}};
}

template <class Scalar>
void Deconv2d<Scalar>::forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>&,
                               std::vector<Scalar>& scratch) const {
  const long K = g_.patch_size(), N = B * g_.patches(), cout = g_.channels;
  const Scalar* Wm = p;                                       // [K, Cin]
  Eigen::Map<const Vec<Scalar>> bias(p + K * in_.c, cout);    // [Cout]
  if (scratch.size() < size_t(K * N)) scratch.resize(size_t(K * N));
  Scalar* cols = scratch.data();                              // [K, B*P]
  gemm(Op::N, Op::N, K, N, in_.c, Wm, K, x, in_.c, cols, K, false);  // cols = W x
  std::fill(y, y + B * g_.image_size(), Scalar(0));
  col2im(g_, B, cols, y);  // y = col2im(cols)
  Eigen::Map<Mat<Scalar>> Y(y, cout, long(B) * g_.height * g_.width);
  Y.colwise() += bias;  // y += b
}

template <class Scalar>
void Deconv2d<Scalar>::backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B,
                                const LayerCache<Scalar>&, Scalar* dx, Scalar* dp,
                                std::vector<Scalar>& scratch) const {
  const long K = g_.patch_size(), N = B * g_.patches(), cout = g_.channels;
  const Scalar* Wm = p;                                      // [K, Cin]
  Eigen::Map<const Mat<Scalar>> dY(dy, cout, long(B) * g_.height * g_.width);  // [Cout, B*Ho*Wo]
  Eigen::Map<Vec<Scalar>> dbias(dp + K * in_.c, cout);       // [Cout]
  if (scratch.size() < size_t(K * N)) scratch.resize(size_t(K * N));
  Scalar* dcols = scratch.data();                            // [K, B*P]
  im2col(g_, B, dy, dcols);                                        // dL/dcols = im2col(dy)
  gemm(Op::N, Op::T, K, in_.c, N, dcols, K, x, in_.c, dp, K, true);  // dL/dW += dcols x'
  dbias += dY.rowwise().sum();                                            // dL/db += sum over pixels of dy
  if (!dx) return;
  gemm(Op::T, Op::N, in_.c, N, K, Wm, K, dcols, K, dx, in_.c, false);  // dL/dx = W' dcols
}

template <class Scalar>
void deconv2d_naive(Shape3 in, int cout, int k, int s, int p, int B, const Scalar* x, const Scalar* weight,
                    const Scalar* bias, Scalar* y) {
  const int Ho = (in.h - 1) * s - 2 * p + k, Wo = (in.w - 1) * s - 2 * p + k;
  for (int b = 0; b < B; ++b)
    for (int oh = 0; oh < Ho; ++oh)
      for (int ow = 0; ow < Wo; ++ow)
        for (int o = 0; o < cout; ++o) y[((long(b) * Ho + oh) * Wo + ow) * cout + o] = bias[o];
  for (int b = 0; b < B; ++b)
    for (int h = 0; h < in.h; ++h)
      for (int w = 0; w < in.w; ++w)
        for (int c = 0; c < in.c; ++c)
          for (int i = 0; i < k; ++i)
            for (int j = 0; j < k; ++j) {
              const int oh = h * s - p + i, ow = w * s - p + j;
              if (oh < 0 || oh >= Ho || ow < 0 || ow >= Wo) continue;
              for (int o = 0; o < cout; ++o)
                y[((long(b) * Ho + oh) * Wo + ow) * cout + o] +=
                    weight[((long(c) * k + i) * k + j) * cout + o] * x[((long(b) * in.h + h) * in.w + w) * in.c + c];
            }
}

template class Deconv2d<float>;
template class Deconv2d<double>;
template void deconv2d_naive<float>(Shape3, int, int, int, int, int, const float*, const float*, const float*,
                                    float*);
template void deconv2d_naive<double>(Shape3, int, int, int, int, int, const double*, const double*,
                                     const double*, double*);

}  // namespace cslens::nn
