// The convolutional auto-encoder: a chain of layers over one flat parameter vector.
//
// Dimension legend: B = batch, (H, W, C) = frame (48 x 64 x 3), F = features (20),
//                   L = layers, P = parameters.
// Default architecture (that of ../shared/bench/torch_cae.py), every conv k4 s2 p1:
//   encoder  conv 3->32 ReLU, conv 32->64 ReLU, conv 64->128 ReLU   (48x64 -> 24x32 -> 12x16 -> 6x8)
//            linear 6144->254 ReLU, linear 254->20 tanh              (the features)
//   decoder  linear 20->254 ReLU, linear 254->6144 ReLU,
//            deconv 128->64 ReLU, deconv 64->32 ReLU, deconv 32->3 sigmoid
// Flattening is channels last: the 6x8x128 map becomes index (h*8 + w)*128 + c.
// Layer i's parameters are the slice [offset(i), offset(i) + layer(i).num_params()) of the flat
// vector; within it each layer's ParamViews (weight, then bias) are row-major tensors.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "nn/activation.hpp"
#include "nn/layer.hpp"
#include "nn/winograd.hpp"

namespace cslens::nn {

struct CaeConfig {
  int height = 48, width = 64, channels = 3;   // frame
  std::vector<int> conv_channels = {32, 64, 128};
  int kernel = 4, stride = 2, padding = 1;     // every conv and deconv
  int hidden = 254;                            // fully connected layer beside the code
  int features = 20;                           // F
  // How the convolutions compute (Winograd or the im2col reference): not architecture, not saved.
  ConvAlgorithm conv = ConvAlgorithm::Auto;
  // How the products compute (gemm.hpp): Fp32, or Bf16 operands with FP32 sums (a float model
  // only; the parameters, gradients and Adam stay FP32). Not architecture: the checkpoint records it
  // as a training setting (/training attribute precision), and inference always runs Fp32 (codec.hpp).
  Precision precision = Precision::Fp32;
  // Throws std::invalid_argument naming the field, e.g. when the decoder cannot reproduce H x W.
  void validate() const;
  std::string conv_channels_str() const;                 // "32,64,128"
  static std::vector<int> parse_channels(const std::string& s);  // throws std::invalid_argument
};

template <class Scalar>
class Cae {
 public:
  using Vec = std::vector<Scalar>;

  // Per-run buffers of one thread: every layer's output and cache, two gradient buffers.
  struct Workspace {
    std::vector<Vec> out;                     // out[i] = act_i(layer_i(in_i))   (B, out_i)
    std::vector<LayerCache<Scalar>> cache;    // per layer
    Vec grad_a, grad_b;                       // dL/d(activation), ping-pong (B, largest map)
    Vec scratch;                              // the layers' working memory, kept between calls
  };

  explicit Cae(const CaeConfig& config);  // validates the config
  const CaeConfig& config() const { return config_; }
  int num_layers() const { return int(layers_.size()); }
  const Layer<Scalar>& layer(int i) const { return *layers_.at(i); }
  Activation activation(int i) const { return acts_.at(i); }
  const std::string& layer_name(int i) const { return names_.at(i); }  // "encoder/conv0"
  long offset(int i) const { return offsets_.at(i); }
  long num_params() const { return offsets_.back(); }
  int code_layer() const { return code_layer_; }  // the layer whose output is the features
  long frame_size() const { return long(config_.height) * config_.width * config_.channels; }

  // Initial weights from a seed (mt19937_64, platform independent), every weight ~ U(-a, a):
  //   Init::He     a = sqrt(6 / fan_in), biases 0 (keeps the activations' variance through ReLUs)
  //   Init::Torch  a = 1 / sqrt(fan_in), biases likewise (PyTorch's default; its activations shrink
  //                about sixfold in variance per layer, which leaves a deep CAE on the mean image)
  enum class Init { He, Torch };
  Vec init_params(uint64_t seed, Init init = Init::He) const;

  // Runs layers [first, last) on x (B, in_first); the result is ws.out[last - 1].
  void forward(const Scalar* p, const Scalar* x, int B, Workspace& ws, int first, int last) const;
  // Auto-encoding loss of x (B, H, W, C) in [0, 1] against itself; N = element count of the whole
  // minibatch (see loss.hpp). Returns the sum of squared errors of these B frames; grad (P) = dL/dp
  // (written whole: what was there does not matter).
  // weight (B, H, W, C) or nullptr: the weighted loss of loss.hpp, and the weighted sum is returned.
  double loss_grad(const Scalar* p, const Scalar* x, int B, long N, Workspace& ws, Scalar* grad,
                   const Scalar* weight = nullptr) const;
  // features (B, F) of frames x (B, H, W, C) in [0, 1]
  void encode(const Scalar* p, const Scalar* x, int B, Workspace& ws, Scalar* features) const;
  // frames (B, H, W, C) in [0, 1] from features (B, F)
  void decode(const Scalar* p, const Scalar* features, int B, Workspace& ws, Scalar* frames) const;

 private:
  void add(std::unique_ptr<Layer<Scalar>> l, Activation a, std::string name);
  CaeConfig config_;
  std::vector<std::unique_ptr<Layer<Scalar>>> layers_;
  std::vector<Activation> acts_;
  std::vector<std::string> names_;
  std::vector<long> offsets_ = {0};
  int code_layer_ = -1;
};

}  // namespace cslens::nn
