// Optimisers over one flat parameter vector and its matching gradient vector.
//   Sgd  : p -= lr * g                                  (the paper's equations (5) and (6))
//   Adam : m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2;
//          p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)   (Kingma & Ba; as PyTorch)
// State (m, v, t) is plain data so checkpoints can store and resume it bit for bit.
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

namespace cslens {

// Half-cosine step-size decay: lr at p = 0, lr * end_fraction at p = 1 (p in [0, 1]).
//   lr(p) = lr * (end_fraction + (1 - end_fraction) (1 + cos(pi p)) / 2)
inline double half_cosine_lr(double lr, double end_fraction, double p) {
  return lr * (end_fraction + (1.0 - end_fraction) * 0.5 * (1.0 + std::cos(M_PI * p)));
}

template <class Scalar>
struct AdamState {
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  Vec m, v;      // first and second moment estimates (n)
  long t = 0;    // steps taken
};

template <class Scalar>
struct Adam {
  using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  AdamState<Scalar> state;

  void step(Eigen::Ref<Vec> p, const Eigen::Ref<const Vec>& g) {
    if (p.size() != g.size()) throw std::invalid_argument("Adam: parameter and gradient sizes differ");
    if (state.m.size() != p.size()) {
      state.m = Vec::Zero(p.size());
      state.v = Vec::Zero(p.size());
      state.t = 0;
    }
    ++state.t;
    const Scalar b1 = Scalar(beta1), b2 = Scalar(beta2);
    const Scalar c1 = Scalar(1.0 - std::pow(beta1, double(state.t)));  // bias corrections
    const Scalar c2 = Scalar(1.0 - std::pow(beta2, double(state.t)));
    const Scalar step = Scalar(lr) / c1;
    const Scalar e = Scalar(eps);
    const Scalar inv_sqrt_c2 = Scalar(1) / std::sqrt(c2);
    // One element at a time with exact IEEE operations (std::sqrt): Eigen's vectorised sqrt is an
    // approximation, so with it an element's update would depend on whether it falls in a vector
    // packet or in the scalar tail, that is on the vector's length and alignment, and a batch split
    // differently (threads, MPI ranks) would round differently. The compiler vectorises this loop
    // with exact instructions (sqrtps; -fno-math-errno, lib/core/CMakeLists.txt).
    Scalar* __restrict m = state.m.data();
    Scalar* __restrict v = state.v.data();
    Scalar* __restrict x = p.data();
    const Scalar* __restrict d = g.data();
    for (Eigen::Index i = 0; i < p.size(); ++i) {
      m[i] = b1 * m[i] + (Scalar(1) - b1) * d[i];                 // m = b1 m + (1-b1) g
      v[i] = b2 * v[i] + (Scalar(1) - b2) * (d[i] * d[i]);        // v = b2 v + (1-b2) g^2
      x[i] -= step * m[i] / (std::sqrt(v[i]) * inv_sqrt_c2 + e);  // p -= lr/c1 m / (sqrt(v)/sqrt(c2) + eps)
    }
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
