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
    state.m = b1 * state.m + (Scalar(1) - b1) * g;                   // m = b1 m + (1-b1) g
    state.v = b2 * state.v + (Scalar(1) - b2) * g.cwiseProduct(g);   // v = b2 v + (1-b2) g^2
    // p -= lr/c1 * m / (sqrt(v)/sqrt(c2) + eps)
    p.array() -= step * state.m.array() / (state.v.array().sqrt() * inv_sqrt_c2 + e);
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
