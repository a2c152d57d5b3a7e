// Runs a Cae over a batch split across threads, deterministically for a given thread count.
//
// Dimension legend: B = batch, T = threads, P = parameters, F = features, (H, W, C) = frame.
// Thread t takes the contiguous images [t*B/T, (t+1)*B/T), with its own Workspace and its own
// gradient (P); the parts are then summed in thread order, so the result depends on the seed and
// on T but never on scheduling. Thread 0 is the calling thread.
#pragma once
#include <vector>

#include "nn/cae.hpp"

namespace cslens::nn {

template <class Scalar>
class CaeRunner {
 public:
  using Vec = typename Cae<Scalar>::Vec;
  CaeRunner(const Cae<Scalar>& model, int threads);  // throws std::invalid_argument if threads < 1
  int threads() const { return threads_; }

  // grad (P, resized) = dL/dp of the minibatch MSE of x (B, H, W, C); returns the sum of squared errors.
  // weight (B, H, W, C) or nullptr: the weighted MSE of loss.hpp (and its weighted sum).
  double loss_grad(const Scalar* p, const Scalar* x, int B, Vec& grad, const Scalar* weight = nullptr);
  // Sum of squared reconstruction errors of x (n, H, W, C), in chunks of `chunk` frames per thread.
  double squared_error(const Scalar* p, const Scalar* x, long n, int chunk = 128);
  void encode(const Scalar* p, const Scalar* x, long n, Scalar* features, int chunk = 128);  // (n, F)
  void decode(const Scalar* p, const Scalar* features, long n, Scalar* frames, int chunk = 128);

 private:
  template <class Fn>
  void run(long n, const Fn& fn);  // fn(thread, begin, end) on T contiguous ranges of [0, n)
  const Cae<Scalar>& model_;
  int threads_;
  std::vector<typename Cae<Scalar>::Workspace> ws_;  // (T)
  std::vector<Vec> grads_;                           // (T) of (P), thread 0 writes grad directly
};

}  // namespace cslens::nn
