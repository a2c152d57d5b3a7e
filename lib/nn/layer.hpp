// The interface every CAE layer implements, and the per-image shape it maps between.
//
// A layer owns no numbers. Its parameters live in the model's one flat vector and it reads them
// through named views at `p` (its slice); its gradient is the matching slice `dp` of the flat
// gradient, into which backward ACCUMULATES (+=) so that the caller zeroes it once per step, unless
// the layer says it writes (=) its slice instead (writes_gradient(): the model then skips zeroing
// it, which for the linear layers, 90 % of the CAE's parameters, is most of the zeroing).
// Per-run state (a convolution's transformed input) lives in a LayerCache the caller owns;
// backward reads that cache as const and writes only dx and dp.
//
// Dimension legend: B = batch, (H, W, C) = one image or feature map, channels last; a vector is
// (1, 1, n). Every activation buffer is contiguous (B, H, W, C).
//
// Storage is std::vector everywhere in lib/nn's interface and members; Eigen appears only as Maps
// and function-local temporaries. lib/nn may be compiled for a wider vector ISA than its callers
// (CSLENS_NN_NATIVE), and Eigen's heap alignment depends on the ISA, so an Eigen-owned buffer must
// never be allocated on one side and freed on the other.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

namespace cslens::nn {

struct Shape3 {
  int h = 1, w = 1, c = 1;
  long size() const { return long(h) * w * c; }
  bool operator==(const Shape3& o) const { return h == o.h && w == o.w && c == o.c; }
  std::string str() const;  // "48x64x3"
};

// One named parameter tensor of a layer, as stored in the checkpoint (row-major `shape`).
struct ParamView {
  std::string name;          // "weight" or "bias"
  long offset = 0;           // from the start of the layer's slice
  std::vector<long> shape;   // e.g. [Cout, k, k, Cin]
  long size() const;
};

template <class Scalar>
struct LayerCache {
  std::vector<Scalar> cols;    // Winograd convolutions: V (Conv2d) or A x AT (Deconv2d)
  std::vector<Scalar> filter;  // Winograd convolutions: the transformed weights U
};

template <class Scalar>
class Layer {
 public:
  virtual ~Layer() = default;
  virtual std::string kind() const = 0;  // "conv", "deconv", "linear"
  virtual Shape3 in_shape() const = 0;
  virtual Shape3 out_shape() const = 0;
  virtual std::vector<ParamView> params() const = 0;
  long num_params() const;
  // PyTorch's default initialisation: every entry ~ U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
  virtual long fan_in() const = 0;

  // y (B, out) = layer(x (B, in)); may fill `cache` for backward. `scratch` is working memory the
  // caller keeps between calls (its contents mean nothing afterwards), so that big temporaries are
  // not allocated, zeroed and faulted in on every minibatch.
  virtual void forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>& cache,
                       std::vector<Scalar>& scratch) const = 0;
  // Given dy = dL/dy (B, out): dp += dL/dp (dp = dL/dp when writes_gradient()); dx = dL/dx (B, in)
  // unless dx is null.
  virtual void backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B,
                        const LayerCache<Scalar>& cache, Scalar* dx, Scalar* dp,
                        std::vector<Scalar>& scratch) const = 0;
  virtual bool writes_gradient() const { return false; }
};

}  // namespace cslens::nn
