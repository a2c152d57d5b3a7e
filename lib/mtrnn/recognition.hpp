// Recognition (paper, III-C): weights frozen, only Cs(0) free. The network runs closed loop from
// IO(0) and a candidate Cs(0); the error is eq. (7): all IO nodes at the first predicted frame,
// only the image nodes at the last frame. Beyond the paper: several restarts per task (from zero
// and from the trained Cs(0) values that fit best before any step), all tasks and restarts batched
// in one pass, and the best restart kept.
//
// Dimension legend:  E = tasks, R = restarts per task, K = candidate (trained) Cs(0) values,
//                    IO / Cs = group sizes, F = image nodes (n_image), T = frames.
#pragma once
#include <functional>
#include <vector>

#include "mtrnn/bptt.hpp"

namespace cslens::mtrnn {

struct RecognitionTask {
  MatR<float> io0;    // (E, IO) scaled IO at frame 0 (the network's input)
  MatR<float> first;  // (E, IO) target of the first predicted frame (the paper's t = 1 term)
  MatR<float> goal;   // (E, F)  scaled image features of the goal (the t = T term)
  int T = 144;
  // Leave-one-out (validation on the training tasks): task e neither starts from nor is drawn to
  // candidate exclude[e] (-1: none). Empty: no exclusion.
  std::vector<int> exclude;
};

// Beyond the paper, a prior that keeps the recognised Cs(0) among the trained ones (the candidates):
// the minimised objective is  eq. (7) + prior * P(Cs(0)), with the soft minimum of the squared
// distances to the K candidates c_k,
//   P(c) = -sigma^2 log sum_k exp(-|c - c_k|^2 / sigma^2),   dP/dc = sum_k w_k 2 (c - c_k),
//   w = softmax_k(-|c - c_k|^2 / sigma^2),
// sigma = prior_sigma, or (0) the median distance of a candidate to its nearest other candidate.
// The step size falls along a half cosine from lr to lr * lr_end over the iterations.
struct RecognitionConfig {
  int iterations = 3000;
  double lr = 0.02;       // Adam step size on Cs(0)
  double lr_end = 1.0;    // final step size as a fraction of lr
  int restarts = 8;       // per task: zero plus the (restarts - 1) best-fitting candidates; 0: all K + 1
  double prior = 0.0;     // weight of P (0: plain eq. (7), as the paper)
  double prior_sigma = 0; // width of P; 0: the candidates' median nearest-neighbour distance
  int threads = 1;        // the restarts split over threads (each one's descent is its own)
  bool over_ranks = false;  // under MPI: the restarts split over the ranks too, the results gathered on every rank
  void validate() const;  // throws std::invalid_argument
};

// The settings cslens recognises with by default (`cslens recognize`), beyond the paper's plain
// eq. (7): a prior towards the trained Cs(0) values and a decaying step, chosen on the world by the
// eq. (7) error and the recognised points' distance to the trained ones, and by Experiment A's
// executed motions pulling the box (bench/RESULTS.md). With the IO(0) noise of train-mtrnn, a sharp
// prior (weight 30, width 0.1 against the trained points' spacing of about 0.35) met Experiment A
// on every model measured (three MTRNN seeds, two CAEs), where the width of the spacing did on
// three of four. 1,000 steps instead of the struct's 3,000: chosen on the training tasks (the
// leave-one-out recognitions of recognize-validation over 10 MTRNN seeds reach the same mean
// objective, 0.7013, as 3,000 steps; bench/RESULTS.md, "Speed", 2026-12-24). The struct's own
// defaults stay the paper's method (prior 0, constant step).
RecognitionConfig tuned_recognition_config();

struct RecognitionResult {
  MatR<double> cs0;           // (E, Cs) best Cs(0) per task (lowest objective)
  Vec<double> loss;           // (E) its eq. (7) error
  Vec<double> prior;          // (E) its P (0 without candidates or with prior = 0)
  double sigma = 0;           // the prior's width used
  MatR<double> restart_loss;  // (E, R) eq. (7) error at each restart's best objective
  MatR<double> restart_cs0;   // (E*R, Cs) each restart's starting point
  std::vector<int> best_restart;  // (E)
};

// P of each row of cs (B, Cs) against the candidates (K, Cs) (zeros when K = 0); adds
// rho dP/dCs(0) to grad (B, Cs) when given.
// exclude (optional, B entries): row b ignores candidate exclude[b] (-1: none).
Vec<double> soft_min_prior(const Eigen::Ref<const MatR<float>>& cs, const Eigen::Ref<const MatR<float>>& candidates,
                           double sigma, double rho, MatR<float>* grad = nullptr,
                           const std::vector<int>* exclude = nullptr);

// sigma of P for these candidates: the median distance to the nearest other candidate (1 if K < 2
// or all coincide).
double candidate_spacing(const Eigen::Ref<const MatR<float>>& candidates);

// candidates: (K, Cs) trained Cs(0) values (K may be 0: then every restart starts from zero
// jittered by a fixed pattern). progress(iteration, mean best error) is called every ~1 %.
RecognitionResult recognize(const Architecture& arch, const ParamsView<float>& p, const RecognitionTask& task,
                            const Eigen::Ref<const MatR<float>>& candidates, const RecognitionConfig& cfg,
                            const std::function<void(int, double)>& progress = {});

}  // namespace cslens::mtrnn
