// The unrolled MTRNN: forward over T steps and back-propagation through time, side by side.
//
// Dimension legend:  B = sequences in the batch, T = frames per sequence, N = neurons,
//                    IO / Cf / Cs = group sizes (architecture.hpp). Batches are step-major:
//                    row s*B + n of a (T*B, .) matrix is sequence n at frame s.
// Equations (paper, II-C), for s = 1 .. T-1:
//   x(s)    = [ x_io(s) | y_ctx(s-1) ]                               input: IO part, then Cf and Cs outputs
//   x_io(1) = T(0);  x_io(s) = a T(s-1) + (1 - a) y_io(s-1)  (s >= 2) input mixing, a = 1 open loop
//   u(s)    = (1 - 1/tau) u(s-1) + (1/tau) (W x(s) + b)               eq. (1)
//   y(s)    = tanh(u(s))                                             eq. (2)
//   u(0)    = [ 0 | 0 | Cs(0) ]  (the learned Cs(0) is the slow context's initial internal state)
//   E       = sum_s sum_n sum_i w(s, i) (y_io(n, s, i) - R(n, s, i))^2  eq. (4), or eq. (7) via w
// T is the teacher (the input), R the target (equal to T in training), w a (T, IO) weight table.
#pragma once
#include <Eigen/Core>

#include "mtrnn/architecture.hpp"

namespace cslens::mtrnn {

template <class S> using MatR = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <class S> using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using RowVec = Eigen::Matrix<S, 1, Eigen::Dynamic>;

// Named views of the flat parameter vector [W | b].
template <class S>
struct ParamsView {
  Eigen::Map<const MatR<S>> W;  // (N, N) W(i, j) = w_ij, from neuron j to neuron i
  Eigen::Map<const Vec<S>> b;   // (N)
  ParamsView(const S* theta, int N) : W(theta, N, N), b(theta + long(N) * N, N) {}
};
template <class S>
struct GradView {
  Eigen::Map<MatR<S>> dW;  // (N, N)
  Eigen::Map<Vec<S>> db;   // (N)
  GradView(S* g, int N) : dW(g, N, N), db(g + long(N) * N, N) {}
};

// What the loss compares: targets R and the per-frame, per-IO-node weights w.
template <class S>
struct LossSpec {
  MatR<S> target;  // (T*B, IO) R; rows of frames whose weights are all zero are never read
  MatR<S> weight;  // (T, IO) w(s, i); row 0 is ignored (frame 0 is given, not predicted)
  bool uniform = false;  // every w(s >= 1, i) = 1 (training): skips the weighting

  static LossSpec training(const MatR<S>& teacher, int T, int n_io);  // eq. (4)
  // eq. (7): all IO nodes at frame 1, the first n_image nodes at frame T-1.
  static LossSpec recognition(const MatR<S>& target, int T, int n_io, int n_image);
};

// Forward cache: per-run state, written by forward() and read (const) by backward().
template <class S>
struct Trajectory {
  int B = 0, T = 0;
  double a = 1.0;  // input mixing used
  MatR<S> X;       // ((T-1)*B, N) x(s) for s = 1 .. T-1, block s-1
  MatR<S> Y;       // (T*B, N)     y(s) for s = 0 .. T-1, block s
  MatR<S> U;       // (B, N)       u(T-1), the final internal state
  auto y(int s) const { return Y.middleRows(long(s) * B, B); }
  auto x(int s) const { return X.middleRows(long(s - 1) * B, B); }
};

// Scratch space of backward(), kept between calls to avoid allocation.
template <class S>
struct BackwardWorkspace {
  MatR<S> dZ;      // ((T-1)*B, N) dE/d(W x(s) + b), block s-1
  MatR<S> dU, dY;  // (B, N) dE/du(s), dE/dy(s)
  MatR<S> dX;      // (B, N) dE/dx(s)
};

// The weights of one parameter vector as forward() and backward() use them: W (masked when the
// architecture has a mask) and, for the float path's products, W^T. prepare_weights makes them once
// per parameter update for every part and iteration that shares them; a call given none makes its
// own (the same values, so the same bits).
template <class S>
struct Weights {
  MatR<S> W;   // (N, N)
  MatR<S> Wt;  // (N, N) W^T; empty for double, whose products are Eigen expressions
};
template <class S>
void prepare_weights(const Architecture& arch, const ParamsView<S>& p, Weights<S>& w);

// Runs eq. (1)-(3) from u(0) = [0 | 0 | cs0] for T frames. `teacher` is (T*B, IO) when a > 0,
// at least (B, IO) when a == 0 (only frame 0 is read). Throws std::invalid_argument on shapes.
template <class S>
void forward(const Architecture& arch, const ParamsView<S>& p, const Eigen::Ref<const MatR<S>>& cs0,
             const Eigen::Ref<const MatR<S>>& teacher, double a, int T, Trajectory<S>& out,
             const Weights<S>* weights = nullptr);

// E of the trajectory; per_sequence (B), when given, receives each sequence's share.
template <class S>
double loss(const Trajectory<S>& tr, const LossSpec<S>& spec, int n_io, Vec<double>* per_sequence = nullptr);

// Accumulates dE/dW, dE/db into `dparams` (when not null, length param_count) and dE/dCs(0)
// into dcs0 (B, Cs). Gradients flow through the feedback path x_io(s) <- (1 - a) y_io(s-1).
// E_out, when not null, receives E as loss() gives it (in float, summed in another order: equal to
// within rounding), computed on the way from the terms the gradient needs anyway.
template <class S>
void backward(const Architecture& arch, const ParamsView<S>& p, const Trajectory<S>& tr,
              const LossSpec<S>& spec, S* dparams, Eigen::Ref<MatR<S>> dcs0, BackwardWorkspace<S>& ws,
              double* E_out = nullptr, const Weights<S>* weights = nullptr);

// Step-major (T*B, n) from sequence-major data: src[(n*T + s)*d + i] -> out(s*B + n, i).
template <class S, class Src>
MatR<S> step_major(const Src* src, int B, int T, int d) {
  MatR<S> out(long(T) * B, d);
  for (int n = 0; n < B; ++n)
    for (int s = 0; s < T; ++s)
      for (int i = 0; i < d; ++i) out(long(s) * B + n, i) = S(src[(long(n) * T + s) * d + i]);
  return out;
}

}  // namespace cslens::mtrnn
