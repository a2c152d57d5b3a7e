#include "nn/runner.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

#include "core/ranks.hpp"
#include "nn/elementwise.hpp"
#include "nn/loss.hpp"

namespace cslens::nn {

template <class Scalar>
CaeRunner<Scalar>::CaeRunner(const Cae<Scalar>& model, int threads, int parts, bool over_ranks)
    : model_(model), threads_(threads), parts_(parts), over_ranks_(over_ranks && ranks::size() > 1) {
  if (threads < 1) throw std::invalid_argument("threads must be at least 1, got " + std::to_string(threads));
  if (parts < 0) throw std::invalid_argument("parts must be at least 1 (0: one per thread), got " + std::to_string(parts));
  if (over_ranks_ && parts < ranks::size())
    throw std::invalid_argument("each minibatch is split into " + std::to_string(parts) + " parts, fewer than the " +
                                std::to_string(ranks::size()) + " MPI ranks; give --parts " +
                                std::to_string(ranks::size()) + " or more (the model depends on the parts, not the ranks)");
  ws_.resize(threads);
  team_ = std::make_unique<ThreadTeam>(threads);
}

template <class Scalar>
template <class Fn>
void CaeRunner<Scalar>::run(long n, const Fn& fn) {
  const int T = int(std::min<long>(threads_, std::max<long>(n, 1)));
  team_->run(T, [&](int t) { fn(t, n * t / T, n * (t + 1) / T); });  // rethrows the lowest thread's error
}

template <class Scalar>
double CaeRunner<Scalar>::loss_grad(const Scalar* p, const Scalar* x, int B, Vec& grad, const Scalar* weight,
                                    const Then* then) {
  const long P = model_.num_params(), fs = model_.frame_size(), N = long(B) * fs;
  const int K = parts_ > 0 ? parts_ : std::min(threads_, B);
  const ranks::Span mine = over_ranks_ ? ranks::my_share(K) : ranks::Span{0, K};
  std::vector<double> sse(size_t(K), 0.0);
  grad.resize(size_t(P));
  // Each part's gradient in a buffer of its own (a vector, as `grad`): the GEMMs' results depend on
  // the alignment of what they write, so every part is computed into memory of the same kind.
  if (long(grads_.size()) < K) grads_.resize(size_t(K));
  for (long k = std::max<long>(mine.begin, over_ranks_ ? 0 : 1); k < mine.end; ++k) grads_[size_t(k)].resize(size_t(P));
  run(mine.size(), [&](int t, long k0, long k1) {  // this process's parts, contiguous runs of them per thread
    for (long k = mine.begin + k0; k < mine.begin + k1; ++k) {
      Scalar* g = (k == 0 && !over_ranks_ ? grad : grads_[size_t(k)]).data();
      const long b0 = long(B) * k / K, b1 = long(B) * (k + 1) / K;
      if (b1 > b0)  // the model writes the whole of g
        sse[size_t(k)] = model_.loss_grad(p, x + b0 * fs, int(b1 - b0), N, ws_[t], g, weight ? weight + b0 * fs : nullptr);
      else
        std::fill(g, g + P, Scalar(0));
    }
  });
  constexpr long block = 8192;  // elements summed and handed to `then` at a time (32 KB of floats)
  if (over_ranks_) {
    std::vector<const Scalar*> own;
    for (long k = mine.begin; k < mine.end; ++k) own.push_back(grads_[size_t(k)].data());
    ranks::reduce_scatter_in_order(own.data(), P, K, grad.data());  // this rank's slice of g_0 + g_1 + ... in part order
    ranks::gather(sse.data(), long(K));
    if (then) {
      const ranks::Span slice = ranks::my_share(P);
      run(slice.size(), [&](int, long i0, long i1) {
        for (long b = slice.begin + i0; b < slice.begin + i1; b += block) (*then)(b, std::min(b + block, slice.begin + i1));
      });
    }
  } else if (K > 1 || then) {
    // dL/dp = sum over parts in part order; each thread adds up one slice of the parameters, so
    // every element sees the same additions in the same order for any scheduling
    run(P, [&](int, long i0, long i1) {
      for (long b = i0; b < i1; b += block) {
        const long e = std::min(b + block, i1);
        for (int k = 1; k < K; ++k) {
          const Scalar* gk = grads_[size_t(k)].data();
          if constexpr (std::is_same_v<Scalar, float>) elementwise::add_into(grad.data() + b, gk + b, e - b);
          else for (long i = b; i < e; ++i) grad[i] += gk[i];
        }
        if (then) (*then)(b, e);
      }
    });
  }
  double total = 0;
  for (double s : sse) total += s;
  return total;
}

template <class Scalar>
double CaeRunner<Scalar>::squared_error(const Scalar* p, const Scalar* x, long n, int chunk) {
  const long fs = model_.frame_size(), nc = (n + chunk - 1) / chunk;
  const ranks::Span mine = over_ranks_ ? ranks::my_share(nc) : ranks::Span{0, nc};
  std::vector<double> sse(size_t(nc), 0.0);
  run(mine.size(), [&](int t, long c0, long c1) {
    for (long c = mine.begin + c0; c < mine.begin + c1; ++c) {
      const long i = c * chunk;
      const int b = int(std::min<long>(chunk, n - i));
      model_.forward(p, x + i * fs, b, ws_[t], 0, model_.num_layers());
      sse[size_t(c)] = squared_error_of(ws_[t].out.back().data(), x + i * fs, b * fs);
    }
  });
  if (over_ranks_ && nc > 0) ranks::gather(sse.data(), nc);
  double total = 0;
  for (double s : sse) total += s;
  return total;
}

// Chunks of `chunk` frames from the first frame on, whole chunks per thread: each frame is computed
// in the same chunk for any thread count, so the features are the same bits for any count.
template <class Scalar>
template <class Fn>
void CaeRunner<Scalar>::chunks(long n, int chunk, const Fn& fn) {
  const long nc = (n + chunk - 1) / chunk;
  run(nc, [&](int t, long c0, long c1) {
    for (long c = c0; c < c1; ++c) fn(t, c * chunk, int(std::min<long>(chunk, n - c * chunk)));
  });
}

template <class Scalar>
void CaeRunner<Scalar>::encode(const Scalar* p, const Scalar* x, long n, Scalar* features, int chunk) {
  const long fs = model_.frame_size(), F = model_.config().features;
  chunks(n, chunk, [&](int t, long i, int b) { model_.encode(p, x + i * fs, b, ws_[t], features + i * F); });
}

template <class Scalar>
void CaeRunner<Scalar>::decode(const Scalar* p, const Scalar* features, long n, Scalar* frames, int chunk) {
  const long fs = model_.frame_size(), F = model_.config().features;
  chunks(n, chunk, [&](int t, long i, int b) { model_.decode(p, features + i * F, b, ws_[t], frames + i * fs); });
}

template class CaeRunner<float>;
template class CaeRunner<double>;

}  // namespace cslens::nn
