#include "mtrnn/trainer.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "core/ranks.hpp"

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
  if (decay_begin < 0 || decay_end < 0) throw std::invalid_argument("final-phase iterations must be >= 0");
  if (!(lr_end > 0 && lr_end <= 1)) throw std::invalid_argument("final step-size fraction lr_end must lie in (0, 1]");
  if (std::isnan(mixing_end) || mixing_end > 1)
    throw std::invalid_argument("final input mixing must lie in [0, 1] (or be negative: unchanged)");
  if (!(final_weight >= 0)) throw std::invalid_argument("final-frame image weight must be >= 0");
  if (!(cs0_l2 >= 0)) throw std::invalid_argument("Cs(0) L2 prior weight must be >= 0");
  if (!(io0_noise >= 0)) throw std::invalid_argument("IO(0) noise sigma must be >= 0");
  if (parts < 1) throw std::invalid_argument("the batch must be split into at least 1 part");
}

namespace {
double phase(const TrainConfig& c, long it) {  // p of the final phase, in [0, 1]
  if (c.decay_end <= c.decay_begin || it <= c.decay_begin) return 0.0;
  if (it >= c.decay_end) return 1.0;
  return double(it - c.decay_begin) / double(c.decay_end - c.decay_begin);
}
}  // namespace

double TrainConfig::lr_at(long it) const {
  const double p = phase(*this, it);
  return p == 0.0 ? lr : half_cosine_lr(lr, lr_end, p);
}

double TrainConfig::mixing_at(long it) const {
  const double p = phase(*this, it);
  return mixing_end < 0 || p == 0.0 ? mixing : mixing + (mixing_end - mixing) * p;
}

Trainer::Trainer(Architecture arch, TrainConfig cfg, MatR<S> teacher, int B, int T, int threads, bool over_ranks)
    : arch_(std::move(arch)), cfg_(cfg), teacher_(std::move(teacher)), B_(B), T_(T), threads_(threads),
      over_ranks_(over_ranks && ranks::size() > 1) {
  arch_.validate();
  cfg_.validate();
  if (B < 1 || T < 2) throw std::invalid_argument("training needs B >= 1 sequences of T >= 2 frames");
  if (cfg_.parts > B)
    throw std::invalid_argument("the batch of " + std::to_string(B) + " sequences cannot be split into " +
                                std::to_string(cfg_.parts) + " parts");
  if (threads < 1) throw std::invalid_argument("training needs at least 1 thread");
  team_ = std::make_unique<ThreadTeam>(threads);
  if (over_ranks_ && cfg_.parts < ranks::size())
    throw std::invalid_argument("the batch is split into " + std::to_string(cfg_.parts) + " parts, fewer than the " +
                                std::to_string(ranks::size()) + " MPI ranks; give --parts " +
                                std::to_string(ranks::size()) + " or more (the model depends on the parts, not the ranks)");
  if (teacher_.rows() != long(T) * B || teacher_.cols() != arch_.n_io)
    throw std::invalid_argument("teacher is (" + std::to_string(teacher_.rows()) + ", " +
                                std::to_string(teacher_.cols()) + "), expected (T*B, IO) = (" +
                                std::to_string(long(T) * B) + ", " + std::to_string(arch_.n_io) + ")");
  const long P = param_count(arch_), N = arch_.N();
  for (int k = 0; k < cfg_.parts; ++k) {
    Part q;
    q.b0 = int(long(k) * B / cfg_.parts);
    q.B = int(long(k + 1) * B / cfg_.parts) - q.b0;
    q.teacher.resize(long(T) * q.B, arch_.n_io);
    for (int s = 0; s < T; ++s) q.teacher.middleRows(long(s) * q.B, q.B) = teacher_.middleRows(long(s) * B + q.b0, q.B);
    q.spec = LossSpec<S>::training(q.teacher, T, arch_.n_io);
    if (cfg_.final_weight != 1.0) {  // w(T-1, image nodes) = final_weight
      q.spec.uniform = false;
      q.spec.weight.row(T - 1).head(arch_.n_image).setConstant(S(cfg_.final_weight));
    }
    if (cfg_.io0_noise > 0) q.input = q.teacher;
    q.grad = Vec<S>::Zero(P);
    parts_.push_back(std::move(q));
  }
  theta_ = Vec<S>::Zero(P + long(B) * arch_.n_cs);
  grad_ = Vec<S>::Zero(theta_.size());
  std::mt19937_64 rng(cfg_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (long k = 0; k < N * N; ++k)  // W ~ N(0, s^2) on kept connections; b = 0; Cs(0) = 0
    theta_[k] = (arch_.masked() && !arch_.mask[k]) ? S(0) : S(cfg_.init_scale * normal(rng));
  if (cfg_.io0_noise > 0) input_ = teacher_.topRows(B);
  adam_.lr = cfg_.lr;
  adam_.beta1 = cfg_.beta1;
  adam_.beta2 = cfg_.beta2;
  adam_.eps = cfg_.eps;
  sgd_.lr = cfg_.lr;
}

double Trainer::prior() const {  // cs0_l2 sum_n |Cs_n(0)|^2
  return cfg_.cs0_l2 == 0.0 ? 0.0 : cfg_.cs0_l2 * double(cs0().template cast<double>().squaredNorm());
}

double Trainer::loss() const {
  const LossSpec<S>& first = parts_[0].spec;  // the whole batch's spec: the same weights
  LossSpec<S> spec = LossSpec<S>::training(teacher_, T_, arch_.n_io);
  spec.uniform = first.uniform;
  spec.weight = first.weight;
  Trajectory<S> tr;
  forward<S>(arch_, params(), cs0(), teacher_, cfg_.mixing_at(iteration_), T_, tr);
  return mtrnn::loss<S>(tr, spec, arch_.n_io) + prior();
}

// input_: T(0) + sigma z on the image nodes, z drawn from (seed, iteration), sequence by sequence.
void Trainer::draw_io0_noise() {
  std::seed_seq seq{uint64_t(cfg_.seed), uint64_t(iteration_), uint64_t(0x10a0)};
  std::mt19937_64 rng(seq);
  std::normal_distribution<double> normal(0.0, cfg_.io0_noise);
  for (int n = 0; n < B_; ++n)
    for (int i = 0; i < arch_.n_image; ++i) input_(n, i) = teacher_(n, i) + S(normal(rng));
  for (Part& q : parts_) q.input.topRows(q.B) = input_.middleRows(q.b0, q.B);
}

// Forward, loss and BPTT of one part; dcs0 (B, Cs) receives its rows [b0, b0 + B).
void Trainer::run_part(Part& q, const ParamsView<S>& p, const Weights<S>& w, double a, S* dcs0) {
  const Eigen::Map<const MatR<S>> cs0(theta_.data() + param_count(arch_) + long(q.b0) * arch_.n_cs, q.B, arch_.n_cs);
  forward<S>(arch_, p, cs0, cfg_.io0_noise > 0 ? q.input : q.teacher, a, T_, q.traj, &w);
  q.grad.setZero();
  Eigen::Map<MatR<S>> d(dcs0 + long(q.b0) * arch_.n_cs, q.B, arch_.n_cs);
  backward<S>(arch_, p, q.traj, q.spec, q.grad.data(), d, q.ws, &q.loss, &w);  // eq. (4) on the way
}

StepResult Trainer::step() {
  StepResult r;
  const long P = param_count(arch_);
  const ParamsView<S> p = params();
  if (cfg_.io0_noise > 0) draw_io0_noise();
  const double a = cfg_.mixing_at(iteration_);
  grad_.setZero();                                                   // zero_grad
  S* dcs0_ptr = grad_.data() + P;
  // This process's parts (all of them, or this rank's share); parts k0 + t, k0 + t + threads, ... on
  // thread t; the sums below are in part order whatever the thread or rank count.
  const int K = int(parts_.size());
  const ranks::Span mine = over_ranks_ ? ranks::my_share(K) : ranks::Span{0, K};
  const int nt = std::max(1, std::min<int>(threads_, int(mine.size())));
  prepare_weights(arch_, p, weights_);  // once for every part
  auto work = [&](int t) {
    for (long k = mine.begin + t; k < mine.end; k += nt) run_part(parts_[size_t(k)], p, weights_, a, dcs0_ptr);
  };
  team_->run(nt, work);
  r.loss = 0;
  if (over_ranks_) {  // exchange: the parts' gradients (summed in part order), losses and dE/dCs(0) rows
    std::vector<const S*> own;
    for (long k = mine.begin; k < mine.end; ++k) own.push_back(parts_[size_t(k)].grad.data());
    ranks::sum_in_order(own.data(), P, K, grad_.data());
    std::vector<double> losses(size_t(K), 0.0);
    std::vector<long> rows(size_t(K) + 1);
    for (int k = 0; k < K; ++k) {
      losses[size_t(k)] = parts_[size_t(k)].loss;
      rows[size_t(k) + 1] = long(parts_[size_t(k)].b0 + parts_[size_t(k)].B) * arch_.n_cs;
    }
    ranks::gather(losses.data(), long(K));
    ranks::gather(dcs0_ptr, rows);
    for (double l : losses) r.loss += l;                             // eq. (4) (+ weighting), in part order
  } else {
    grad_.head(P) = parts_[0].grad;                                  // dE/d[W | b] = g_0 + g_1 + ... as ranks add them
    for (size_t k = 1; k < parts_.size(); ++k) grad_.head(P) += parts_[k].grad;
    for (const Part& q : parts_) r.loss += q.loss;                  // eq. (4) (+ weighting)
  }
  r.loss += prior();
  Eigen::Map<MatR<S>> dcs0(dcs0_ptr, B_, arch_.n_cs);
  if (cfg_.cs0_l2 != 0.0) dcs0 += S(2 * cfg_.cs0_l2) * cs0();        // d/dCs(0) cs0_l2 |Cs(0)|^2
  r.grad_norm = double(grad_.template cast<double>().norm());
  r.finite = std::isfinite(r.loss) && std::isfinite(r.grad_norm);
  if (!r.finite) return r;  // keep theta as it was: the caller decides what to do
  if (cfg_.clip_norm > 0 && r.grad_norm > cfg_.clip_norm)
    grad_ *= S(cfg_.clip_norm / r.grad_norm);                        // g <- g * c / |g|
  if (cfg_.optimizer == OptimizerKind::Adam) {
    adam_.lr = cfg_.lr_at(iteration_);
    adam_.step(theta_, grad_);
  } else {
    sgd_.lr = cfg_.lr_at(iteration_);
    sgd_.step(theta_, grad_);                                        // eq. (5), (6)
  }
  ++iteration_;
  return r;
}

}  // namespace cslens::mtrnn
