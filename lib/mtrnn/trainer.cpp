#include "mtrnn/trainer.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

namespace cslens::mtrnn {

std::string to_string(OptimizerKind k) { return k == OptimizerKind::Adam ? "adam" : "sgd"; }

OptimizerKind optimizer_from_string(const std::string& s) {
  if (s == "adam") return OptimizerKind::Adam;
  if (s == "sgd") return OptimizerKind::Sgd;
  throw std::invalid_argument("unknown optimiser '" + s + "' (expected adam or sgd)");
}

void TrainConfig::validate() const {
  if (!(lr > 0)) throw std::invalid_argument("learning rate must be > 0");
  if (!(mixing >= 0 && mixing <= 1)) throw std::invalid_argument("input mixing a must lie in [0, 1]");
  if (!(clip_norm >= 0)) throw std::invalid_argument("gradient clip norm must be >= 0 (0 = off)");
  if (!(beta1 >= 0 && beta1 < 1 && beta2 >= 0 && beta2 < 1 && eps > 0))
    throw std::invalid_argument("Adam needs 0 <= beta1, beta2 < 1 and eps > 0");
  if (!(init_scale >= 0)) throw std::invalid_argument("init scale must be >= 0");
}

Trainer::Trainer(Architecture arch, TrainConfig cfg, MatR<S> teacher, int B, int T)
    : arch_(std::move(arch)), cfg_(cfg), teacher_(std::move(teacher)), B_(B), T_(T) {
  arch_.validate();
  cfg_.validate();
  if (B < 1 || T < 2) throw std::invalid_argument("training needs B >= 1 sequences of T >= 2 frames");
  if (teacher_.rows() != long(T) * B || teacher_.cols() != arch_.n_io)
    throw std::invalid_argument("teacher is (" + std::to_string(teacher_.rows()) + ", " +
                                std::to_string(teacher_.cols()) + "), expected (T*B, IO) = (" +
                                std::to_string(long(T) * B) + ", " + std::to_string(arch_.n_io) + ")");
  spec_ = LossSpec<S>::training(teacher_, T, arch_.n_io);
  const long P = param_count(arch_), N = arch_.N();
  theta_ = Vec<S>::Zero(P + long(B) * arch_.n_cs);
  grad_ = Vec<S>::Zero(theta_.size());
  std::mt19937_64 rng(cfg_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (long k = 0; k < N * N; ++k)  // W ~ N(0, s^2) on kept connections; b = 0; Cs(0) = 0
    theta_[k] = (arch_.masked() && !arch_.mask[k]) ? S(0) : S(cfg_.init_scale * normal(rng));
  adam_.lr = cfg_.lr;
  adam_.beta1 = cfg_.beta1;
  adam_.beta2 = cfg_.beta2;
  adam_.eps = cfg_.eps;
  sgd_.lr = cfg_.lr;
}

double Trainer::loss() const {
  Trajectory<S> tr;
  forward<S>(arch_, params(), cs0(), teacher_, cfg_.mixing, T_, tr);
  return mtrnn::loss<S>(tr, spec_, arch_.n_io);
}

StepResult Trainer::step() {
  StepResult r;
  const long P = param_count(arch_);
  const ParamsView<S> p = params();
  forward<S>(arch_, p, cs0(), teacher_, cfg_.mixing, T_, traj_);
  r.loss = mtrnn::loss<S>(traj_, spec_, arch_.n_io);                 // eq. (4)
  grad_.setZero();                                                   // zero_grad
  Eigen::Map<MatR<S>> dcs0(grad_.data() + P, B_, arch_.n_cs);
  backward<S>(arch_, p, traj_, spec_, grad_.data(), dcs0, ws_);      // dE/dtheta
  r.grad_norm = double(grad_.template cast<double>().norm());
  r.finite = std::isfinite(r.loss) && std::isfinite(r.grad_norm);
  if (!r.finite) return r;  // keep theta as it was: the caller decides what to do
  if (cfg_.clip_norm > 0 && r.grad_norm > cfg_.clip_norm)
    grad_ *= S(cfg_.clip_norm / r.grad_norm);                        // g <- g * c / |g|
  if (cfg_.optimizer == OptimizerKind::Adam)
    adam_.step(theta_, grad_);
  else
    sgd_.step(theta_, grad_);                                        // eq. (5), (6)
  ++iteration_;
  return r;
}

}  // namespace cslens::mtrnn
