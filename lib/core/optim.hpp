// Optimisers over one flat parameter vector and its matching gradient vector.
//   Sgd  : p -= lr * g                                  (the paper's equations (5) and (6))
//   Adam : m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2;
//          p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)   (Kingma & Ba; as PyTorch)
// State (m, v, t) is plain data so checkpoints can store and resume it bit for bit.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace cslens {

// Half-cosine step-size decay: lr at p = 0, lr * end_fraction at p = 1 (p in [0, 1]).
//   lr(p) = lr * (end_fraction + (1 - end_fraction) (1 + cos(pi p)) / 2)
inline double half_cosine_lr(double lr, double end_fraction, double p) {
  return lr * (end_fraction + (1.0 - end_fraction) * 0.5 * (1.0 + std::cos(M_PI * p)));
}

// The moments are std::vectors, not Eigen vectors, so that they start on a 64-byte boundary as the
// parameters and gradients do (lib/core/allocation.cpp; Eigen's own allocations are 16-byte
// aligned): the update streams all four, and with the moments split across cache lines it took
// twice as long.
template <class Scalar>
struct AdamState {
  std::vector<Scalar> m, v;  // first and second moment estimates (n)
  long t = 0;    // steps taken
};

template <class Scalar>
struct Adam {
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  AdamState<Scalar> state;

  // The constants of one step (bias corrections at the new step count).
  struct Step {
    Scalar b1, b2, step, inv_sqrt_c2, e;
  };

  // Counts a step over n parameters (sizing the moments, zero, on first use) and returns its
  // constants; update() then applies it to any ranges of the elements, in any order or on any
  // thread or MPI rank: each element's update is its own.
  Step begin_step(Eigen::Index n) {
    if (Eigen::Index(state.m.size()) != n) {
      state.m.assign(size_t(n), Scalar(0));
      state.v.assign(size_t(n), Scalar(0));
      state.t = 0;
    }
    ++state.t;
    const Scalar c1 = Scalar(1.0 - std::pow(beta1, double(state.t)));  // bias corrections
    const Scalar c2 = Scalar(1.0 - std::pow(beta2, double(state.t)));
    return {Scalar(beta1), Scalar(beta2), Scalar(lr) / c1, Scalar(1) / std::sqrt(c2), Scalar(eps)};
  }

  // Elements [i0, i1) of p (and of the moments), one at a time with exact IEEE operations
  // (std::sqrt): Eigen's vectorised sqrt is an approximation, so with it an element's update
  // would depend on whether it falls in a vector packet or in the scalar tail, that is on the
  // vector's length and alignment, and a batch split differently (threads, MPI ranks) would round
  // differently. The compiler vectorises this loop with exact instructions (sqrtps;
  // -fno-math-errno, lib/core/CMakeLists.txt).
  void update(const Step& s, Scalar* x, const Scalar* d, Eigen::Index i0, Eigen::Index i1) {
    Scalar* __restrict m = state.m.data();
    Scalar* __restrict v = state.v.data();
    for (Eigen::Index i = i0; i < i1; ++i) {
      m[i] = s.b1 * m[i] + (Scalar(1) - s.b1) * d[i];                    // m = b1 m + (1-b1) g
      v[i] = s.b2 * v[i] + (Scalar(1) - s.b2) * (d[i] * d[i]);           // v = b2 v + (1-b2) g^2
      x[i] -= s.step * m[i] / (std::sqrt(v[i]) * s.inv_sqrt_c2 + s.e);   // p -= lr/c1 m / (sqrt(v)/sqrt(c2) + eps)
    }
  }

  void step(Eigen::Ref<Vec> p, const Eigen::Ref<const Vec>& g) {
    if (p.size() != g.size()) throw std::invalid_argument("Adam: parameter and gradient sizes differ");
    const Step s = begin_step(p.size());
    update(s, p.data(), g.data(), 0, p.size());
  }
};

template <class Scalar>
struct Sgd {
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  double lr = 1e-2;
  void step(Eigen::Ref<Vec> p, const Eigen::Ref<const Vec>& g) {
    if (p.size() != g.size()) throw std::invalid_argument("Sgd: parameter and gradient sizes differ");
    p -= Scalar(lr) * g;  // p -= lr g
  }
};

}  // namespace cslens
