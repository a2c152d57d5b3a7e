// Element-wise activations, forward and backward side by side.
// Backward is written in terms of the OUTPUT y (which the model keeps), never the input:
//   ReLU:    y = max(0, z)          dz = dy * [y > 0]
//   Tanh:    y = tanh(z)            dz = dy * (1 - y^2)
//   Sigmoid: y = 1 / (1 + e^-z)     dz = dy * y (1 - y)
// Identity leaves both passes unchanged.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <type_traits>

#include "nn/elementwise.hpp"

namespace cslens::nn {

enum class Activation { Identity, Relu, Tanh, Sigmoid };

std::string activation_name(Activation a);      // "identity", "relu", "tanh", "sigmoid"
Activation activation_from_name(const std::string& s);  // throws std::invalid_argument

// y (n) = act(y) in place. The reference: Eigen's expressions, which Debian's default target
// vectorises with SSE2.
template <class Scalar>
void activation_forward_reference(Activation a, Scalar* y, long n) {
  Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>> v(y, n);
  switch (a) {
    case Activation::Identity: break;
    case Activation::Relu: v = v.max(Scalar(0)); break;                        // max(0, z)
    case Activation::Tanh: v = v.tanh(); break;                                // tanh(z)
    case Activation::Sigmoid: v = Scalar(1) / (Scalar(1) + (-v).exp()); break;  // 1/(1+e^-z)
  }
}

// dz (n) = dy * act'(z), from the forward output y; dz may alias dy but not y. Plain loops: the
// compiler vectorises them, where Eigen's select() ran one element at a time. The reference.
template <class Scalar>
void activation_backward_reference(Activation a, const Scalar* y, const Scalar* dy, Scalar* dz, long n) {
  switch (a) {
    case Activation::Identity:
      if (dz != dy) std::copy(dy, dy + n, dz);
      break;
    case Activation::Relu:  // dy [y > 0]
      for (long i = 0; i < n; ++i) {
        const Scalar d = dy[i];  // loaded unconditionally, so that the select has no branch
        dz[i] = y[i] > Scalar(0) ? d : Scalar(0);
      }
      break;
    case Activation::Tanh:  // dy (1 - y^2)
      for (long i = 0; i < n; ++i) dz[i] = dy[i] * (Scalar(1) - y[i] * y[i]);
      break;
    case Activation::Sigmoid:  // dy y (1 - y)
      for (long i = 0; i < n; ++i) dz[i] = dy[i] * y[i] * (Scalar(1) - y[i]);
      break;
  }
}

// The passes the model runs: for float, ReLU, the sigmoid and the backward passes are
// elementwise.hpp's kernels for the build machine's CPU, the same bits as the references; the rest
// (double, the 20 features' tanh) are the references.
template <class Scalar>
void activation_forward(Activation a, Scalar* y, long n) {
  if constexpr (std::is_same_v<Scalar, float>) {
    if (a == Activation::Relu) return elementwise::relu(y, n);
    if (a == Activation::Sigmoid) return elementwise::sigmoid(y, n);
  }
  activation_forward_reference(a, y, n);
}

template <class Scalar>
void activation_backward(Activation a, const Scalar* y, const Scalar* dy, Scalar* dz, long n) {
  if constexpr (std::is_same_v<Scalar, float>) {
    switch (a) {
      case Activation::Identity: break;
      case Activation::Relu: return elementwise::relu_backward(y, dy, dz, n);
      case Activation::Tanh: return elementwise::tanh_backward(y, dy, dz, n);
      case Activation::Sigmoid: return elementwise::sigmoid_backward(y, dy, dz, n);
    }
  }
  activation_backward_reference(a, y, dy, dz, n);
}

}  // namespace cslens::nn
