// Runs a Cae over a batch split into parts, deterministically.
//
// Dimension legend: B = batch, T = threads, K = parts, P = parameters, F = features, (H, W, C) = frame.
// Part k is the contiguous images [k*B/K, (k+1)*B/K), computed with its own Workspace into its own
// gradient (P); the parts' gradients are then added in part order. With a fixed K (`parts` > 0)
// the result depends on K alone: any thread count, and any number of MPI ranks when `over_ranks`
// (rank r computes the parts ranks::share(K, r, P), core/ranks.hpp). With parts = 0 there is one
// part per thread (K = T), as the benchmarks use it. Thread 0 is the calling thread.
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include "core/thread_team.hpp"
#include "nn/cae.hpp"

namespace cslens::nn {

template <class Scalar>
class CaeRunner {
 public:
  using Vec = typename Cae<Scalar>::Vec;
  // Throws std::invalid_argument if threads < 1, or over_ranks without enough parts for the ranks.
  CaeRunner(const Cae<Scalar>& model, int threads, int parts = 0, bool over_ranks = false);
  int threads() const { return threads_; }
  ThreadTeam& team() { return *team_; }  // the threads the runner computes on, for the caller's own passes

  // grad (P, resized) = dL/dp of the minibatch MSE of x (B, H, W, C); returns the sum of squared errors.
  // Over ranks only this rank's slice ranks::my_share(P) of grad is summed: the caller updates that
  // share of the parameters and shares it (ranks::all_gather_slices).
  // weight (B, H, W, C) or nullptr: the weighted MSE of loss.hpp (and its weighted sum).
  // then (or nullptr): then(i0, i1) as soon as grad's elements [i0, i1) are summed, on the thread
  // that summed them, over blocks that cover grad (this rank's slice) once; the optimiser's pass
  // there reads the block from cache instead of the whole gradient from memory again.
  using Then = std::function<void(long, long)>;
  double loss_grad(const Scalar* p, const Scalar* x, int B, Vec& grad, const Scalar* weight = nullptr,
                   const Then* then = nullptr);
  // Sum of squared reconstruction errors of x (n, H, W, C): each chunk of `chunk` frames summed on
  // its own, the chunks added in order (the same for any thread count; with over_ranks the chunks
  // are shared over the ranks too, and every rank gets the total).
  double squared_error(const Scalar* p, const Scalar* x, long n, int chunk = 128);
  // (n, F) features, and frames back from features, in chunks of `chunk` frames (the same for any thread
  // count, and for any chunk: each frame is computed alone, test CaeRunner.EncodeAndDecodeDoNotDependOnTheChunk);
  // 32 frames, as a training part, keep the working memory small
  void encode(const Scalar* p, const Scalar* x, long n, Scalar* features, int chunk = 32);  // (n, F)
  void decode(const Scalar* p, const Scalar* features, long n, Scalar* frames, int chunk = 32);

 private:
  template <class Fn>
  void run(long n, const Fn& fn);  // fn(thread, begin, end) on T contiguous ranges of [0, n)
  template <class Fn>
  void chunks(long n, int chunk, const Fn& fn);  // fn(thread, first frame, frames) for each chunk
  const Cae<Scalar>& model_;
  int threads_, parts_;
  bool over_ranks_;
  std::unique_ptr<ThreadTeam> team_;                 // (T) kept alive between steps
  std::vector<typename Cae<Scalar>::Workspace> ws_;  // (T)
  std::vector<Vec> grads_;                           // (K) of (P) this process's parts; part 0 writes grad directly (one rank)
};

}  // namespace cslens::nn
