#include "nn/cae.hpp"

#include <algorithm>
#include <random>
#include <sstream>
#include <stdexcept>

#include "nn/conv2d.hpp"
#include "nn/deconv2d.hpp"
#include "nn/linear.hpp"
#include "nn/loss.hpp"

namespace cslens::nn {

void CaeConfig::validate() const {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("CAE config: " + what);
  };
  need(height > 0 && width > 0 && channels > 0, "frame height, width and channels must be positive");
  need(!conv_channels.empty(), "at least one convolution layer is needed");
  for (int c : conv_channels) need(c > 0, "conv_channels must be positive");
  need(kernel > 0 && stride > 0 && padding >= 0 && padding < kernel,
       "need kernel > 0, stride > 0, 0 <= padding < kernel");
  need(hidden > 0, "hidden must be positive");
  need(features > 0, "features must be positive");
  // Follow the encoder's map sizes, then check that the mirrored decoder returns to H x W.
  std::vector<int> hs = {height}, ws = {width};
  for (size_t i = 0; i < conv_channels.size(); ++i) {
    int h = (hs.back() + 2 * padding - kernel) / stride + 1, w = (ws.back() + 2 * padding - kernel) / stride + 1;
    need(hs.back() + 2 * padding >= kernel && ws.back() + 2 * padding >= kernel && h > 0 && w > 0,
         "convolution " + std::to_string(i) + " gets a map smaller than the kernel");
    hs.push_back(h);
    ws.push_back(w);
  }
  for (size_t i = conv_channels.size(); i > 0; --i) {
    int h = (hs[i] - 1) * stride - 2 * padding + kernel, w = (ws[i] - 1) * stride - 2 * padding + kernel;
    need(h == hs[i - 1] && w == ws[i - 1],
         "the decoder would turn " + std::to_string(hs[i]) + "x" + std::to_string(ws[i]) + " into " +
             std::to_string(h) + "x" + std::to_string(w) + ", not the encoder's " + std::to_string(hs[i - 1]) +
             "x" + std::to_string(ws[i - 1]) + "; choose a frame size, kernel, stride and padding that invert");
  }
}

std::string CaeConfig::conv_channels_str() const {
  std::string s;
  for (size_t i = 0; i < conv_channels.size(); ++i) s += (i ? "," : "") + std::to_string(conv_channels[i]);
  return s;
}

std::vector<int> CaeConfig::parse_channels(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stoi(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw std::invalid_argument("conv channels '" + s + "': expected comma-separated integers like 32,64,128");
    }
  }
  return v;
}

template <class Scalar>
void Cae<Scalar>::add(std::unique_ptr<Layer<Scalar>> l, Activation a, std::string name) {
  offsets_.push_back(offsets_.back() + l->num_params());
  layers_.push_back(std::move(l));
  acts_.push_back(a);
  names_.push_back(std::move(name));
}

template <class Scalar>
Cae<Scalar>::Cae(const CaeConfig& c) : config_(c) {
  c.validate();
  Shape3 s{c.height, c.width, c.channels};
  for (size_t i = 0; i < c.conv_channels.size(); ++i) {
    PatchGeometry g{s.h, s.w, s.c, c.kernel, c.stride, c.padding};
    add(std::make_unique<Conv2d<Scalar>>(g, c.conv_channels[i], c.conv, c.precision), Activation::Relu, "encoder/conv" + std::to_string(i));
    s = layers_.back()->out_shape();
  }
  const Shape3 map = s;  // the smallest map, e.g. 6x8x128
  add(std::make_unique<Linear<Scalar>>(map, c.hidden, c.precision), Activation::Relu, "encoder/fc0");
  add(std::make_unique<Linear<Scalar>>(Shape3{1, 1, c.hidden}, c.features, c.precision), Activation::Tanh, "encoder/fc1");
  code_layer_ = num_layers() - 1;
  add(std::make_unique<Linear<Scalar>>(Shape3{1, 1, c.features}, c.hidden, c.precision), Activation::Relu, "decoder/fc0");
  add(std::make_unique<Linear<Scalar>>(Shape3{1, 1, c.hidden}, int(map.size()), c.precision), Activation::Relu, "decoder/fc1");
  s = map;
  const int n = int(c.conv_channels.size());
  for (int i = n - 1; i >= 0; --i) {
    const int cout = i > 0 ? c.conv_channels[i - 1] : c.channels;
    add(std::make_unique<Deconv2d<Scalar>>(s, cout, c.kernel, c.stride, c.padding, c.conv, c.precision),
        i > 0 ? Activation::Relu : Activation::Sigmoid, "decoder/deconv" + std::to_string(n - 1 - i));
    s = layers_.back()->out_shape();
  }
  if (!(s == Shape3{c.height, c.width, c.channels})) throw std::logic_error("CAE: decoder output " + s.str());
}

template <class Scalar>
typename Cae<Scalar>::Vec Cae<Scalar>::init_params(uint64_t seed, Init init) const {
  Vec p(static_cast<size_t>(num_params()), Scalar(0));
  std::mt19937_64 rng(seed);
  for (int i = 0; i < num_layers(); ++i) {
    const double fan = double(layers_[i]->fan_in());
    const double bound = init == Init::He ? std::sqrt(6.0 / fan) : 1.0 / std::sqrt(fan);
    for (const ParamView& v : layers_[i]->params()) {
      if (v.name == "bias" && init == Init::He) continue;  // zero
      for (long k = offsets_[i] + v.offset; k < offsets_[i] + v.offset + v.size(); ++k) {
        const double u = double(rng() >> 11) * 0x1.0p-53;  // U[0, 1), 53 bits
        p[k] = Scalar((2 * u - 1) * bound);                // U(-bound, bound)
      }
    }
  }
  return p;
}

template <class Scalar>
void Cae<Scalar>::forward(const Scalar* p, const Scalar* x, int B, Workspace& ws, int first, int last) const {
  ws.out.resize(layers_.size());
  ws.cache.resize(layers_.size());
  const Scalar* in = x;
  for (int i = first; i < last; ++i) {
    const long n = B * layers_[i]->out_shape().size();
    ws.out[i].resize(size_t(n));
    layers_[i]->forward(p + offsets_[i], in, B, ws.out[i].data(), ws.cache[i], ws.scratch);  // z = layer(in)
    activation_forward(acts_[i], ws.out[i].data(), n);                          // out = act(z)
    in = ws.out[i].data();
  }
}

template <class Scalar>
double Cae<Scalar>::loss_grad(const Scalar* p, const Scalar* x, int B, long N, Workspace& ws, Scalar* grad,
                              const Scalar* weight) const {
  const int L = num_layers();
  forward(p, x, B, ws, 0, L);
  long largest = 0;
  for (int i = 0; i < L; ++i) largest = std::max(largest, B * layers_[i]->out_shape().size());
  ws.grad_a.resize(size_t(largest));
  ws.grad_b.resize(size_t(largest));
  const long n_out = B * frame_size();
  // dL/d(out_L) = 2 w (y - x) / N
  const double sse = mse_backward(ws.out[L - 1].data(), x, n_out, N, ws.grad_a.data(), weight);
  Scalar* g = ws.grad_a.data();      // dL/d(out_i)
  Scalar* gin = ws.grad_b.data();    // dL/d(in_i) = dL/d(out_{i-1})
  for (int i = 0; i < L; ++i)        // zero the slices of the layers that add into theirs
    if (!layers_[i]->writes_gradient())
      std::fill(grad + offsets_[i], grad + offsets_[i] + layers_[i]->num_params(), Scalar(0));
  for (int i = L - 1; i >= 0; --i) {
    const long n = B * layers_[i]->out_shape().size();
    activation_backward(acts_[i], ws.out[i].data(), g, g, n);  // dL/dz = dL/dout * act'(z)
    const Scalar* in = i > 0 ? ws.out[i - 1].data() : x;
    layers_[i]->backward(p + offsets_[i], in, g, B, ws.cache[i], i > 0 ? gin : nullptr, grad + offsets_[i],
                         ws.scratch);
    std::swap(g, gin);
  }
  return sse;
}

template <class Scalar>
void Cae<Scalar>::encode(const Scalar* p, const Scalar* x, int B, Workspace& ws, Scalar* features) const {
  forward(p, x, B, ws, 0, code_layer_ + 1);
  std::copy(ws.out[code_layer_].data(), ws.out[code_layer_].data() + long(B) * config_.features, features);
}

template <class Scalar>
void Cae<Scalar>::decode(const Scalar* p, const Scalar* features, int B, Workspace& ws, Scalar* frames) const {
  forward(p, features, B, ws, code_layer_ + 1, num_layers());
  const Vec& y = ws.out.back();
  std::copy(y.data(), y.data() + long(B) * frame_size(), frames);
}

template class Cae<float>;
template class Cae<double>;

}  // namespace cslens::nn
