// 2-D transposed convolution (PyTorch's ConvTranspose2d without output padding), channels last.
//
// Dimension legend: B = batch, (H, W, Cin) in, (Ho, Wo, Cout) out, k = kernel, s = stride,
//                   p = padding, Ho = (H - 1)*s - 2p + k, K = k*k*Cout, P = H*W.
//   y[b, h*s - p + i, w*s - p + j, o] += weight[c, i, j, o] * x[b, h, w, c]   (then + bias[o]),
// summed over every input pixel (h, w), channel c and kernel offset (i, j) that lands inside y.
// It is the adjoint of Conv2d's linear part over the output's geometry, so it is computed as
// cols [K, B*P] = Wm x, then col2im into y (the image being the OUTPUT, its patch grid the input).
// Parameters (flat, row-major): weight [Cin, k, k, Cout], then bias [Cout]; as a column-major Eigen
// view the weight is Wm [K, Cin].
// Kernel 4, stride 2, padding 1 with >= 8 output channels runs Winograd (winograd.hpp: the adjoint of
// its convolution, whose weight [Cin, k, k, Cout] is exactly this layer's) unless the algorithm says
// Im2col; the im2col path is the reference and the fallback for other geometries.
#pragma once
#include <optional>

#include "nn/layer.hpp"
#include "nn/patches.hpp"
#include "nn/winograd.hpp"

namespace cslens::nn {

template <class Scalar>
class Deconv2d final : public Layer<Scalar> {
 public:
  // in = (H, W, Cin); throws std::invalid_argument on bad sizes, or for Winograd on a geometry it
  // does not fit. prec: how its products compute (gemm.hpp); Bf16 applies to a float layer only.
  Deconv2d(Shape3 in, int out_channels, int kernel, int stride, int padding,
           ConvAlgorithm algo = ConvAlgorithm::Auto, Precision prec = Precision::Fp32);
  std::string kind() const override { return "deconv"; }
  ConvAlgorithm algorithm() const { return wino_ ? ConvAlgorithm::Winograd : ConvAlgorithm::Im2col; }
  Shape3 in_shape() const override { return in_; }
  Shape3 out_shape() const override { return {g_.height, g_.width, g_.channels}; }
  std::vector<ParamView> params() const override;
  long fan_in() const override { return g_.patch_size(); }  // k*k*Cout, as PyTorch computes it
  void forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>& cache,
               std::vector<Scalar>& scratch) const override;
  void backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B, const LayerCache<Scalar>& cache,
                Scalar* dx, Scalar* dp, std::vector<Scalar>& scratch) const override;

 private:
  Shape3 in_;
  PatchGeometry g_;  // geometry of the OUTPUT image; its patch grid is the input (H, W)
  Precision prec_;
  std::optional<StridedWinograd<Scalar>> wino_;  // the convolution g_ -> in_, when running Winograd
};

// Reference: the scatter formula above as plain loops. weight row-major [Cin, k, k, Cout].
template <class Scalar>
void deconv2d_naive(Shape3 in, int out_channels, int kernel, int stride, int padding, int B, const Scalar* x,
                    const Scalar* weight, const Scalar* bias, Scalar* y);

}  // namespace cslens::nn
