// Element-wise activations, forward and backward side by side.
// Backward is written in terms of the OUTPUT y (which the model keeps), never the input:
//   ReLU:    y = max(0, z)          dz = dy * [y > 0]
//   Tanh:    y = tanh(z)            dz = dy * (1 - y^2)
//   Sigmoid: y = 1 / (1 + e^-z)     dz = dy * y (1 - y)
// Identity leaves both passes unchanged.
#pragma once
#include <Eigen/Core>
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

// dz (n) = dy * act'(z), from the forward output y; dz may alias dy but not y.
template <class Scalar>
void activation_backward(Activation a, const Scalar* y, const Scalar* dy, Scalar* dz, long n) {
  Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>> Y(y, n), dY(dy, n);
  Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>> dZ(dz, n);
  switch (a) {
    case Activation::Identity: dZ = dY; break;
    case Activation::Relu: dZ = (Y > Scalar(0)).select(dY, Scalar(0)); break;  // dy [y > 0]
    case Activation::Tanh: dZ = dY * (Scalar(1) - Y * Y); break;               // dy (1 - y^2)
    case Activation::Sigmoid: dZ = dY * Y * (Scalar(1) - Y); break;            // dy y (1 - y)
  }
}

}  // namespace cslens::nn
