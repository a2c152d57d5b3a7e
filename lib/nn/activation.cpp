#include "nn/activation.hpp"

#include <stdexcept>

namespace cslens::nn {

std::string activation_name(Activation a) {
  switch (a) {
    case Activation::Identity: return "identity";
    case Activation::Relu: return "relu";
    case Activation::Tanh: return "tanh";
    case Activation::Sigmoid: return "sigmoid";
  }
  return "?";
}

Activation activation_from_name(const std::string& s) {
  for (Activation a : {Activation::Identity, Activation::Relu, Activation::Tanh, Activation::Sigmoid})
    if (activation_name(a) == s) return a;
  throw std::invalid_argument("unknown activation '" + s + "' (identity, relu, tanh, sigmoid)");
}

}  // namespace cslens::nn
