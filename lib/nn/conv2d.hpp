// 2-D convolution (cross-correlation, as PyTorch's Conv2d), channels last.
//
// Dimension legend: B = batch, (H, W, Cin) in, (Ho, Wo, Cout) out, k = kernel, s = stride,
//                   p = padding, K = k*k*Cin, P = Ho*Wo.
//   y[b, oh, ow, o] = bias[o] + sum_{i, j, c} weight[o, i, j, c] * x[b, oh*s - p + i, ow*s - p + j, c]
// with x = 0 outside the image; Ho = floor((H + 2p - k)/s) + 1.
// Parameters (flat, row-major): weight [Cout, k, k, Cin], then bias [Cout].
// As a column-major Eigen view the weight is Wt [K, Cout], so y [Cout, B*P] = Wt' cols + bias.
// Kernel 4, stride 2, padding 1 with >= 8 input channels runs Winograd (winograd.hpp) unless the
// algorithm says Im2col; the im2col path is the reference and the fallback for other geometries.
#pragma once
#include <optional>

#include "nn/layer.hpp"
#include "nn/patches.hpp"
#include "nn/winograd.hpp"

namespace cslens::nn {

template <class Scalar>
class Conv2d final : public Layer<Scalar> {
 public:
  // Throws std::invalid_argument on bad sizes, or for Winograd on a geometry it does not fit.
  // prec: how its products compute (gemm.hpp); Bf16 applies to a float layer only.
  Conv2d(const PatchGeometry& g, int out_channels, ConvAlgorithm algo = ConvAlgorithm::Auto,
         Precision prec = Precision::Fp32);
  std::string kind() const override { return "conv"; }
  ConvAlgorithm algorithm() const { return wino_ ? ConvAlgorithm::Winograd : ConvAlgorithm::Im2col; }
  Shape3 in_shape() const override { return {g_.height, g_.width, g_.channels}; }
  Shape3 out_shape() const override { return {g_.out_height(), g_.out_width(), cout_}; }
  std::vector<ParamView> params() const override;
  long fan_in() const override { return g_.patch_size(); }
  void forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>& cache,
               std::vector<Scalar>& scratch) const override;
  void backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B, const LayerCache<Scalar>& cache,
                Scalar* dx, Scalar* dp, std::vector<Scalar>& scratch) const override;

 private:
  PatchGeometry g_;
  int cout_;
  Precision prec_;
  std::optional<StridedWinograd<Scalar>> wino_;  // set when the layer runs Winograd
};

// Reference: the formula above as plain loops. weight row-major [Cout, k, k, Cin].
template <class Scalar>
void conv2d_naive(const PatchGeometry& g, int out_channels, int B, const Scalar* x, const Scalar* weight,
                  const Scalar* bias, Scalar* y);

}  // namespace cslens::nn
