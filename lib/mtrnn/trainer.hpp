// Training of the MTRNN by BPTT over the whole batch: weights, biases and each sequence's Cs(0)
// (eq. (5) and (6)) in one flat parameter vector, updated by Adam (default) or plain gradient descent.
//
// Dimension legend:  B = training sequences, T = frames, N = neurons, IO / Cs = group sizes.
// theta layout:  [ W (N*N) | b (N) | Cs(0) (B*Cs, row-major: sequence n's slow context at n*Cs) ]
// Parameters (theta, optimiser state) are apart from the per-iteration state (trajectory, workspace).
#pragma once
#include <cstdint>
#include <string>

#include "core/optim.hpp"
#include "mtrnn/bptt.hpp"

namespace cslens::mtrnn {

using TrainScalar = float;  // measured: float GEMMs and tanh vectorise twice as wide as double

enum class OptimizerKind { Adam, Sgd };
std::string to_string(OptimizerKind k);
OptimizerKind optimizer_from_string(const std::string& s);  // "adam" | "sgd"; throws otherwise

struct TrainConfig {
  OptimizerKind optimizer = OptimizerKind::Adam;
  double lr = 1e-3;          // alpha of eq. (5)/(6) for SGD; Adam's step size
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double mixing = 1.0;       // a: 1 open loop (teacher forcing), 0 closed loop
  double clip_norm = 0.0;    // > 0: rescale the whole gradient to at most this L2 norm
  double init_scale = 0.05;  // W ~ N(0, init_scale^2); b = 0; Cs(0) = 0
  uint64_t seed = 1;
  void validate() const;     // throws std::invalid_argument naming the field
};

struct StepResult {
  double loss = 0;       // E of eq. (4) before the update
  double grad_norm = 0;  // before clipping
  bool finite = true;    // false: loss or gradient was NaN/inf and nothing was updated
};

class Trainer {
 public:
  using S = TrainScalar;
  // teacher: (T*B, IO) step-major scaled data (bptt.hpp); initialises theta from cfg.seed.
  Trainer(Architecture arch, TrainConfig cfg, MatR<S> teacher, int B, int T);

  StepResult step();  // forward, eq. (4), BPTT, clip, optimiser step

  const Architecture& arch() const { return arch_; }
  const TrainConfig& config() const { return cfg_; }
  int B() const { return B_; }
  int T() const { return T_; }
  long iteration() const { return iteration_; }
  Vec<S>& theta() { return theta_; }
  const Vec<S>& theta() const { return theta_; }
  AdamState<S>& adam_state() { return adam_.state; }
  const AdamState<S>& adam_state() const { return adam_.state; }
  void set_iteration(long it) { iteration_ = it; }

  ParamsView<S> params() const { return ParamsView<S>(theta_.data(), arch_.N()); }
  Eigen::Map<const MatR<S>> cs0() const { return {theta_.data() + param_count(arch_), B_, arch_.n_cs}; }
  double loss() const;  // E at the current theta (a forward pass)

 private:
  Architecture arch_;
  TrainConfig cfg_;
  MatR<S> teacher_;  // (T*B, IO)
  int B_, T_;
  LossSpec<S> spec_;
  Vec<S> theta_, grad_;  // (P + B*Cs)
  Adam<S> adam_;
  Sgd<S> sgd_;
  long iteration_ = 0;
  Trajectory<S> traj_;
  BackwardWorkspace<S> ws_;
};

}  // namespace cslens::mtrnn
