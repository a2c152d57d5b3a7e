#include "nn/runner.hpp"

#include "nn/loss.hpp"

#include <exception>
#include <stdexcept>
#include <thread>

namespace cslens::nn {

template <class Scalar>
CaeRunner<Scalar>::CaeRunner(const Cae<Scalar>& model, int threads) : model_(model), threads_(threads) {
  if (threads < 1) throw std::invalid_argument("threads must be at least 1, got " + std::to_string(threads));
  ws_.resize(threads);
  grads_.resize(threads);
}

template <class Scalar>
template <class Fn>
void CaeRunner<Scalar>::run(long n, const Fn& fn) {
  const int T = int(std::min<long>(threads_, std::max<long>(n, 1)));
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(T);
  auto part = [&](int t) {
    try {
      fn(t, n * t / T, n * (t + 1) / T);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  for (int t = 1; t < T; ++t) pool.emplace_back(part, t);
  part(0);
  for (auto& th : pool) th.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

template <class Scalar>
double CaeRunner<Scalar>::loss_grad(const Scalar* p, const Scalar* x, int B, Vec& grad, const Scalar* weight) {
  const long P = model_.num_params(), fs = model_.frame_size(), N = long(B) * fs;
  const int T = std::min(threads_, B);
  std::vector<double> sse(T, 0.0);
  grad.resize(size_t(P));
  run(B, [&](int t, long b0, long b1) {
    Vec& g = t == 0 ? grad : grads_[t];
    g.assign(size_t(P), Scalar(0));
    sse[t] = model_.loss_grad(p, x + b0 * fs, int(b1 - b0), N, ws_[t], g.data(), weight ? weight + b0 * fs : nullptr);
  });
  // dL/dp = sum over thread parts in thread order; each thread adds up one slice of the
  // parameters, so every element sees the same additions in the same order for any scheduling
  if (T > 1)
    run(P, [&](int, long i0, long i1) {
      for (int t = 1; t < T; ++t) {
        const Scalar* gt = grads_[t].data();
        for (long i = i0; i < i1; ++i) grad[i] += gt[i];
      }
    });
  double total = 0;
  for (int t = 0; t < T; ++t) total += sse[t];
  return total;
}

template <class Scalar>
double CaeRunner<Scalar>::squared_error(const Scalar* p, const Scalar* x, long n, int chunk) {
  const long fs = model_.frame_size();
  std::vector<double> sse(threads_, 0.0);
  run(n, [&](int t, long i0, long i1) {
    for (long i = i0; i < i1; i += chunk) {
      const int b = int(std::min<long>(chunk, i1 - i));
      model_.forward(p, x + i * fs, b, ws_[t], 0, model_.num_layers());
      sse[t] += squared_error_of(ws_[t].out.back().data(), x + i * fs, b * fs);
    }
  });
  double total = 0;
  for (double s : sse) total += s;
  return total;
}

template <class Scalar>
void CaeRunner<Scalar>::encode(const Scalar* p, const Scalar* x, long n, Scalar* features, int chunk) {
  const long fs = model_.frame_size(), F = model_.config().features;
  run(n, [&](int t, long i0, long i1) {
    for (long i = i0; i < i1; i += chunk) {
      const int b = int(std::min<long>(chunk, i1 - i));
      model_.encode(p, x + i * fs, b, ws_[t], features + i * F);
    }
  });
}

template <class Scalar>
void CaeRunner<Scalar>::decode(const Scalar* p, const Scalar* features, long n, Scalar* frames, int chunk) {
  const long fs = model_.frame_size(), F = model_.config().features;
  run(n, [&](int t, long i0, long i1) {
    for (long i = i0; i < i1; i += chunk) {
      const int b = int(std::min<long>(chunk, i1 - i));
      model_.decode(p, features + i * F, b, ws_[t], frames + i * fs);
    }
  });
}

template class CaeRunner<float>;
template class CaeRunner<double>;

}  // namespace cslens::nn
