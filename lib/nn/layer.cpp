#include "nn/layer.hpp"

namespace cslens::nn {

std::string Shape3::str() const {
  return std::to_string(h) + "x" + std::to_string(w) + "x" + std::to_string(c);
}

long ParamView::size() const {
  long n = 1;
  for (long d : shape) n *= d;
  return n;
}

template <class Scalar>
long Layer<Scalar>::num_params() const {
  long n = 0;
  for (const auto& v : params()) n += v.size();
  return n;
}

template class Layer<float>;
template class Layer<double>;

}  // namespace cslens::nn
