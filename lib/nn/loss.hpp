// Mean squared error over every element of a batch, as PyTorch's ((y - t)**2).mean().
//   L = (1/N) sum_e (y_e - t_e)^2        dL/dy_e = (2/N) (y_e - t_e)
// N is the element count of the WHOLE minibatch, so that a batch split over threads gives each
// part a gradient with the same scale and the parts just add up.
//
// With weights w (e.g. augment.hpp's object_weights, which weigh a frame's tools and objects more):
//   L = (1/N) sum_e w_e (y_e - t_e)^2    dL/dy_e = (2/N) w_e (y_e - t_e)
#pragma once
#include <Eigen/Core>

namespace cslens::nn {

// Returns sum_e w_e (y_e - t_e)^2 over these n elements (in double); writes dy (n) = (2/N) w (y - t).
// weight (n) may be nullptr: every w_e = 1.
template <class Scalar>
double mse_backward(const Scalar* y, const Scalar* target, long n, long N, Scalar* dy, const Scalar* weight = nullptr) {
  Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>> Y(y, n), T(target, n);
  Eigen::Map<Eigen::Array<Scalar, Eigen::Dynamic, 1>> dY(dy, n);
  dY = Y - T;
  double sum;
  if (weight) {
    Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>> W(weight, n);
    sum = (W.template cast<double>() * dY.template cast<double>().square()).sum();  // sum w (y - t)^2
    dY *= W;
  } else {
    sum = dY.template cast<double>().square().sum();  // sum (y - t)^2
  }
  dY *= Scalar(2.0 / double(N));  // dL/dy = 2 w (y - t) / N
  return sum;
}

template <class Scalar>
double squared_error_of(const Scalar* y, const Scalar* target, long n) {
  Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>> Y(y, n), T(target, n);
  return (Y - T).template cast<double>().square().sum();
}

}  // namespace cslens::nn
