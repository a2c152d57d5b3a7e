// Fully connected layer.
//
// Dimension legend: B = batch, n = inputs (the flattened (H, W, C) map, channels last), m = outputs.
//   y[b, o] = bias[o] + sum_i weight[o, i] * x[b, i]
// Parameters (flat, row-major): weight [m, n], then bias [m]; as a column-major Eigen view the
// weight is Wt [n, m], so Y [m, B] = Wt' X + bias.
#pragma once
#include "nn/gemm.hpp"
#include "nn/layer.hpp"

namespace cslens::nn {

template <class Scalar>
class Linear final : public Layer<Scalar> {
 public:
  // in: the map this layer flattens; out: m. Throws std::invalid_argument on non-positive sizes.
  // prec: how its products compute (gemm.hpp); Bf16 applies to a float layer only.
  Linear(Shape3 in, int out, Precision prec = Precision::Fp32);
  std::string kind() const override { return "linear"; }
  Shape3 in_shape() const override { return in_; }
  Shape3 out_shape() const override { return {1, 1, m_}; }
  std::vector<ParamView> params() const override;
  long fan_in() const override { return in_.size(); }
  void forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>& cache,
               std::vector<Scalar>& scratch) const override;
  void backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B, const LayerCache<Scalar>& cache,
                Scalar* dx, Scalar* dp, std::vector<Scalar>& scratch) const override;
  bool writes_gradient() const override { return true; }  // dp = dL/dp: the products write it

 private:
  Shape3 in_;
  int m_;
  Precision prec_;
};

}  // namespace cslens::nn
