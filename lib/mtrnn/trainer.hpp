// Training of the MTRNN by BPTT over the whole batch: weights, biases and each sequence's Cs(0)
// (eq. (5) and (6)) in one flat parameter vector, updated by Adam (default) or plain gradient descent.
//
// Dimension legend:  B = training sequences, T = frames, N = neurons, IO / Cs = group sizes.
// theta layout:  [ W (N*N) | b (N) | Cs(0) (B*Cs, row-major: sequence n's slow context at n*Cs) ]
// Parameters (theta, optimiser state) are apart from the per-iteration state (trajectory, workspace).
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/optim.hpp"
#include "core/thread_team.hpp"
#include "mtrnn/bptt.hpp"

namespace cslens::mtrnn {

using TrainScalar = float;  // measured: float GEMMs and tanh vectorise twice as wide as double

enum class OptimizerKind { Adam, Sgd };
std::string to_string(OptimizerKind k);
OptimizerKind optimizer_from_string(const std::string& s);  // "adam" | "sgd"; throws otherwise

// Beyond the paper's constant settings, a final phase [decay_begin, decay_end) of the run in which
// the step size falls along a half cosine from lr to lr * lr_end and the input mixing a moves
// linearly from `mixing` to `mixing_end`; from decay_end on both keep their final values. Both are
// functions of the iteration alone, so a resumed run takes exactly the same steps.
//   lr(it) = lr * (lr_end + (1 - lr_end) (1 + cos(pi p)) / 2),  a(it) = mixing + (mixing_end - mixing) p,
//   p = clamp((it - decay_begin) / (decay_end - decay_begin), 0, 1)
// The training error adds to eq. (4) a weight on the image nodes of the last frame (the goal that
// recognition matches) and an L2 prior on each Cs(0) that keeps the space of initial states compact:
//   E = sum_{s, n, i} w(s, i) (y_io - T)^2 + cs0_l2 sum_n |Cs_n(0)|^2,
//   w(s, i) = 1, except w(T-1, image node) = final_weight.
// Initial-state noise: each step, the image nodes of the given IO(0) are fed in as T(0) + sigma z,
// z ~ N(0, 1) drawn from (seed, iteration) alone (so resumed runs draw the same noise); the
// targets stay clean. The first frame then cannot tell the scene apart by itself, and the tool
// and object the network must keep track of go into Cs(0), as the paper reads Cs(0); it also makes
// closed-loop generation from the first frame of an unknown scene stay on the trained motions.
struct TrainConfig {
  OptimizerKind optimizer = OptimizerKind::Adam;
  double lr = 1e-3;          // alpha of eq. (5)/(6) for SGD; Adam's step size
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double mixing = 1.0;       // a: 1 open loop (teacher forcing), 0 closed loop
  double clip_norm = 0.0;    // > 0: rescale the whole gradient to at most this L2 norm
  double init_scale = 0.05;  // W ~ N(0, init_scale^2); b = 0; Cs(0) = 0
  uint64_t seed = 1;
  long decay_begin = 0, decay_end = 0;  // final phase; decay_end <= decay_begin: none
  double lr_end = 1.0;       // step size at the end of the final phase, as a fraction of lr
  double mixing_end = -1;    // a at the end of the final phase; < 0: the same as `mixing`
  double final_weight = 1.0; // w of the last frame's image nodes
  double cs0_l2 = 0.0;       // L2 prior weight on Cs(0)
  double io0_noise = 0.0;    // sigma of the noise on IO(0)'s image nodes (input only)
  // The batch is split into `parts` fixed slices of consecutive sequences (part k: sequences
  // [k B / parts, (k + 1) B / parts)); each part's forward and BPTT run on their own and their
  // gradients and losses are added in part order, so the result depends on `parts` alone, never on
  // how many threads (or ranks) compute them. 1 is the whole batch at once.
  int parts = 1;
  void validate() const;     // throws std::invalid_argument naming the field
  double lr_at(long it) const;
  double mixing_at(long it) const;
};

struct StepResult {
  double loss = 0;       // E (eq. (4) with the config's weighting and prior) before the update
  double grad_norm = 0;  // before clipping
  bool finite = true;    // false: loss or gradient was NaN/inf and nothing was updated
};

class Trainer {
 public:
  using S = TrainScalar;
  // teacher: (T*B, IO) step-major scaled data (bptt.hpp); initialises theta from cfg.seed.
  // `threads` compute the parts side by side (the result is the same for any count). over_ranks:
  // under MPI each rank computes its share of the parts (core/ranks.hpp), the parts' gradients,
  // losses and Cs(0) rows are exchanged, and every rank takes the same step (the same model for
  // any number of ranks); needs cfg.parts >= the ranks.
  Trainer(Architecture arch, TrainConfig cfg, MatR<S> teacher, int B, int T, int threads = 1,
          bool over_ranks = false);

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
  double loss() const;   // E at the current theta (a forward pass, clean IO(0))
  double prior() const;  // the Cs(0) prior's share of E

 private:
  void draw_io0_noise();
  // One slice of the batch: its sequences' teacher, loss and state.
  struct Part {
    int b0 = 0, B = 0;          // sequences [b0, b0 + B)
    MatR<S> teacher, input;     // (T*B, IO) step-major; input: IO(0)'s image nodes carry this step's noise
    LossSpec<S> spec;
    Trajectory<S> traj;
    BackwardWorkspace<S> ws;
    Vec<S> grad;                // (P) dE/d[W | b] of this part
    double loss = 0;
  };
  void run_part(Part& q, const ParamsView<S>& p, const Weights<S>& w, double a, S* dcs0);
  Architecture arch_;
  TrainConfig cfg_;
  MatR<S> teacher_;  // (T*B, IO)
  MatR<S> input_;    // (B, IO) this step's IO(0), image nodes with noise
  int B_, T_, threads_;
  bool over_ranks_;
  Vec<S> theta_, grad_;  // (P + B*Cs)
  Adam<S> adam_;
  Sgd<S> sgd_;
  long iteration_ = 0;
  std::vector<Part> parts_;
  Weights<S> weights_;  // this step's W and W^T, made once and read by every part
  std::unique_ptr<ThreadTeam> team_;  // (threads) kept alive between steps
};

}  // namespace cslens::mtrnn
