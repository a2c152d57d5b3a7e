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

namespace cslens::nn {

enum class Activation { Identity, Relu, Tanh, Sigmoid };

std::string activation_name(Activation a);      // "identity", "relu", "tanh", "sigmoid"
Activation activation_from_name(const std::string& s);  // throws std::invalid_argument

// y (n) = act(y) in place
template <class Scalar>
void activation_forward(Activation a, Scalar* y, long n) {
  Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>> v(y, n);
  switch (a) {
    case Activation::Identity: break;
    case Activation::Relu: v = v.max(Scalar(0)); break;                        // max(0, z)
    case Activation::Tanh: v = v.tanh(); break;                                // tanh(z)
    case Activation::Sigmoid: v = Scalar(1) / (Scalar(1) + (-v).exp()); break;  // 1/(1+e^-z)
  }
}

// dz (n) = dy * act'(z), from the forward output y; dz may alias dy but not y. Plain loops: the
// compiler vectorises them, where Eigen's select() ran one element at a time.
template <class Scalar>
void activation_backward(Activation a, const Scalar* y, const Scalar* dy, Scalar* dz, long n) {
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

}  // namespace cslens::nn
