#include "nn/conv2d.hpp"

#include <algorithm>
#include <stdexcept>

#include "nn/gemm.hpp"

namespace cslens::nn {

template <class Scalar>
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar>
using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

template <class Scalar>
Conv2d<Scalar>::Conv2d(const PatchGeometry& g, int out_channels, ConvAlgorithm algo, Precision prec)
    : g_(g), cout_(out_channels), prec_(prec) {
  g_.validate("Conv2d");
  if (out_channels <= 0) throw std::invalid_argument("Conv2d: out_channels must be positive");
  if (algo == ConvAlgorithm::Winograd && !winograd_fits(g))
    throw std::invalid_argument("Conv2d: Winograd needs kernel 4, stride 2, padding 1 and at least 8 channels");
  if (algo == ConvAlgorithm::Winograd || (algo == ConvAlgorithm::Auto && winograd_fits(g)))
    wino_.emplace(g, out_channels, 0, prec);
}

template <class Scalar>
std::vector<ParamView> Conv2d<Scalar>::params() const {
  const long K = g_.patch_size();
  return {{"weight", 0, {cout_, g_.kernel, g_.kernel, g_.channels}}, {"bias", K * cout_, {cout_}}};
}

template <class Scalar>
void Conv2d<Scalar>::forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>& cache,
                             std::vector<Scalar>& scratch) const {
  const long K = g_.patch_size();
  const Scalar* Wt = p;                                       // [K, Cout]
  if (wino_) {  // y = AT [(G w G') (.) (BT z B)] A + b, see winograd.hpp
    cache.filter.resize(size_t(wino_->filter_size()));       // U (a*a, Cout, 4 Cin)
    cache.cols.resize(size_t(wino_->input_size(B)));         // V (a*a, T, 4 Cin)
    if (scratch.size() < size_t(wino_->output_size(B))) scratch.resize(size_t(wino_->output_size(B)));
    wino_->filter(Wt, cache.filter.data());
    wino_->input(x, B, cache.cols.data());
    wino_->multiply(cache.filter.data(), cache.cols.data(), B, scratch.data());  // M (a*a, T, Cout)
    wino_->output(scratch.data(), B, p + K * cout_, y);
    return;
  }
  // im2col + GEMM a few images at a time, the patch matrix staying in the cache; backward rebuilds it
  Eigen::Map<const Vec<Scalar>> bias(p + K * cout_, cout_);   // [Cout]
  const long P = g_.patches();
  const int chunk = images_per_chunk(K * P, B);
  if (scratch.size() < size_t(K * chunk * P)) scratch.resize(size_t(K * chunk * P));
  for (int b0 = 0; b0 < B; b0 += chunk) {
    const int nb = std::min(chunk, B - b0);
    const long n = nb * P;
    Scalar* cols = scratch.data();                            // [K, nb*P]
    Scalar* yc = y + b0 * P * cout_;                          // [Cout, nb*P]
    im2col(g_, nb, x + b0 * g_.image_size(), cols);
    gemm(prec_, Op::T, Op::N, cout_, n, K, Wt, K, cols, K, yc, cout_, false);  // y = W cols
    Eigen::Map<Mat<Scalar>>(yc, cout_, n).colwise() += bias;            // y += b
  }
}

template <class Scalar>
void Conv2d<Scalar>::backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B,
                              const LayerCache<Scalar>& cache, Scalar* dx, Scalar* dp,
                              std::vector<Scalar>& scratch) const {
  const long K = g_.patch_size(), N = B * g_.patches();
  const Scalar* Wt = p;                                     // [K, Cout]
  Eigen::Map<const Mat<Scalar>> dY(dy, cout_, N);           // [Cout, B*P]
  Eigen::Map<Vec<Scalar>> dbias(dp + K * cout_, cout_);     // [Cout]
  dbias += dY.rowwise().sum();                              // dL/db += sum over pixels of dy
  if (wino_) {  // the transposes of forward's maps, see winograd.hpp
    const long nM = wino_->output_size(B), nU = wino_->filter_size(), nV = dx ? wino_->input_size(B) : 0;
    if (scratch.size() < size_t(nM + nU + nV)) scratch.resize(size_t(nM + nU + nV));
    Scalar *dM = scratch.data(), *dU = dM + nM, *dV = dU + nU;
    wino_->output_adjoint(dy, B, dM);                        // dM = A dy AT
    wino_->multiply_filter_grad(cache.cols.data(), dM, B, dU);  // dU = V dM'
    wino_->filter_adjoint(dU, dp);                           // dL/dW += G' dU G
    if (!dx) return;
    wino_->multiply_input_grad(cache.filter.data(), dM, B, dV);  // dV = U dM
    wino_->input_adjoint(dV, B, nullptr, dx);                    // dL/dx = sum_t scatter(B dV BT)
    return;
  }
  const long P = g_.patches();
  const int chunk = images_per_chunk(K * P, B);
  const long nc = K * chunk * P;
  if (scratch.size() < size_t(2 * nc)) scratch.resize(size_t(2 * nc));
  for (int b0 = 0; b0 < B; b0 += chunk) {
    const int nb = std::min(chunk, B - b0);
    const long n = nb * P;
    Scalar *pc = scratch.data(), *dcols = pc + nc;           // [K, nb*P] each
    const Scalar* dyc = dy + b0 * P * cout_;                 // [Cout, nb*P]
    im2col(g_, nb, x + b0 * g_.image_size(), pc);            // the patches forward used
    gemm(prec_, Op::N, Op::T, K, cout_, n, pc, K, dyc, cout_, dp, K, true);  // dL/dW' += cols dy'
    if (!dx) continue;
    gemm(prec_, Op::N, Op::N, K, n, cout_, Wt, K, dyc, cout_, dcols, K, false);  // dL/dcols = W' dy
    Scalar* dxc = dx + b0 * g_.image_size();
    std::fill(dxc, dxc + nb * g_.image_size(), Scalar(0));
    col2im(g_, nb, dcols, dxc);  // dL/dx = col2im(dL/dcols)
  }
}

template <class Scalar>
void conv2d_naive(const PatchGeometry& g, int cout, int B, const Scalar* x, const Scalar* weight,
                  const Scalar* bias, Scalar* y) {
  const int H = g.height, W = g.width, C = g.channels, k = g.kernel;
  const int Ho = g.out_height(), Wo = g.out_width();
  for (int b = 0; b < B; ++b)
    for (int oh = 0; oh < Ho; ++oh)
      for (int ow = 0; ow < Wo; ++ow)
        for (int o = 0; o < cout; ++o) {
          Scalar acc = bias[o];
          for (int i = 0; i < k; ++i)
            for (int j = 0; j < k; ++j) {
              const int ih = oh * g.stride - g.padding + i, iw = ow * g.stride - g.padding + j;
              if (ih < 0 || ih >= H || iw < 0 || iw >= W) continue;
              for (int c = 0; c < C; ++c)
                acc += weight[((long(o) * k + i) * k + j) * C + c] * x[((long(b) * H + ih) * W + iw) * C + c];
            }
          y[((long(b) * Ho + oh) * Wo + ow) * cout + o] = acc;
        }
}

template class Conv2d<float>;
template class Conv2d<double>;
template void conv2d_naive<float>(const PatchGeometry&, int, int, const float*, const float*, const float*, float*);
template void conv2d_naive<double>(const PatchGeometry&, int, int, const double*, const double*, const double*,
                                   double*);

}  // namespace cslens::nn
