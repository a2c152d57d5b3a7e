#include "nn/deconv2d.hpp"

#include <algorithm>
#include <stdexcept>

#include "nn/gemm.hpp"

namespace cslens::nn {

template <class Scalar>
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar>
using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

template <class Scalar>
Deconv2d<Scalar>::Deconv2d(Shape3 in, int cout, int kernel, int stride, int padding, ConvAlgorithm algo,
                           Precision prec)
    : in_(in), prec_(prec) {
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
  if (algo == ConvAlgorithm::Winograd && !winograd_fits(g_))
    throw std::invalid_argument("Deconv2d: Winograd needs kernel 4, stride 2, padding 1 and at least 8 output channels");
  if (algo == ConvAlgorithm::Winograd || (algo == ConvAlgorithm::Auto && winograd_fits(g_)))
    wino_.emplace(g_, in.c, 0, prec);
}

template <class Scalar>
std::vector<ParamView> Deconv2d<Scalar>::params() const {
  const long K = g_.patch_size();
  return {{"weight", 0, {in_.c, g_.kernel, g_.kernel, g_.channels}}, {"bias", K * in_.c, {g_.channels}}};
}

template <class Scalar>
void Deconv2d<Scalar>::forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>& cache,
                               std::vector<Scalar>& scratch) const {
  const long K = g_.patch_size(), cout = g_.channels;
  const Scalar* Wm = p;                                       // [K, Cin]
  if (wino_) {  // y = conv'(x) + b: the convolution's dx chain with x as its dy, see winograd.hpp
    cache.filter.resize(size_t(wino_->filter_size()));       // U (a*a, Cin, 4 Cout)
    cache.cols.resize(size_t(wino_->output_size(B)));        // A x AT (a*a, T, Cin)
    if (scratch.size() < size_t(wino_->input_size(B))) scratch.resize(size_t(wino_->input_size(B)));
    wino_->filter(Wm, cache.filter.data());
    wino_->output_adjoint(x, B, cache.cols.data());
    wino_->multiply_input_grad(cache.filter.data(), cache.cols.data(), B, scratch.data());  // (a*a, T, 4 Cout)
    wino_->input_adjoint(scratch.data(), B, p + K * in_.c, y);  // y = sum_t scatter(B (.) BT) + b
    return;
  }
  // GEMM + col2im a few images at a time, so that the patch matrix stays in the cache
  Eigen::Map<const Vec<Scalar>> bias(p + K * in_.c, cout);    // [Cout]
  const long P = g_.patches(), img = g_.image_size();
  const int chunk = images_per_chunk(K * P, B);
  if (scratch.size() < size_t(K * chunk * P)) scratch.resize(size_t(K * chunk * P));
  for (int b0 = 0; b0 < B; b0 += chunk) {
    const int nb = std::min(chunk, B - b0);
    Scalar* cols = scratch.data();                            // [K, nb*P]
    Scalar* yc = y + b0 * img;                                // (nb, Ho, Wo, Cout)
    gemm(prec_, Op::N, Op::N, K, nb * P, in_.c, Wm, K, x + b0 * P * in_.c, in_.c, cols, K, false);  // cols = W x
    std::fill(yc, yc + nb * img, Scalar(0));
    col2im(g_, nb, cols, yc);                                 // y = col2im(cols)
    Eigen::Map<Mat<Scalar>>(yc, cout, long(nb) * g_.height * g_.width).colwise() += bias;  // y += b
  }
}

template <class Scalar>
void Deconv2d<Scalar>::backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B,
                                const LayerCache<Scalar>& cache, Scalar* dx, Scalar* dp,
                                std::vector<Scalar>& scratch) const {
  const long K = g_.patch_size(), cout = g_.channels;
  const Scalar* Wm = p;                                      // [K, Cin]
  Eigen::Map<const Mat<Scalar>> dY(dy, cout, long(B) * g_.height * g_.width);  // [Cout, B*Ho*Wo]
  Eigen::Map<Vec<Scalar>> dbias(dp + K * in_.c, cout);       // [Cout]
  dbias += dY.rowwise().sum();                               // dL/db += sum over pixels of dy
  if (wino_) {  // the convolution's forward chain on dy, and its dW with x as its output gradient
    const long nV = wino_->input_size(B), nU = wino_->filter_size(), nM = dx ? wino_->output_size(B) : 0;
    if (scratch.size() < size_t(nV + nU + nM)) scratch.resize(size_t(nV + nU + nM));
    Scalar *V = scratch.data(), *dU = V + nV, *M = dU + nU;
    wino_->input(dy, B, V);                                  // V = BT dy B
    wino_->multiply_filter_grad(V, cache.cols.data(), B, dU); // dU = V (A x AT)'
    wino_->filter_adjoint(dU, dp);                           // dL/dW += G' dU G
    if (!dx) return;
    wino_->multiply(cache.filter.data(), V, B, M);           // M = U' V
    wino_->output(M, B, nullptr, dx);                        // dL/dx = AT M A
    return;
  }
  const long P = g_.patches(), img = g_.image_size();
  const int chunk = images_per_chunk(K * P, B);
  if (scratch.size() < size_t(K * chunk * P)) scratch.resize(size_t(K * chunk * P));
  for (int b0 = 0; b0 < B; b0 += chunk) {
    const int nb = std::min(chunk, B - b0);
    const long n = nb * P;
    Scalar* dcols = scratch.data();                                     // [K, nb*P]
    const Scalar* xc = x + b0 * P * in_.c;                              // [Cin, nb*P]
    im2col(g_, nb, dy + b0 * img, dcols);                               // dL/dcols = im2col(dy)
    gemm(prec_, Op::N, Op::T, K, in_.c, n, dcols, K, xc, in_.c, dp, K, true);  // dL/dW += dcols x'
    if (dx) gemm(prec_, Op::T, Op::N, in_.c, n, K, Wm, K, dcols, K, dx + b0 * P * in_.c, in_.c, false);  // dL/dx = W' dcols
  }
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
