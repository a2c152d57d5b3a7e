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
};

struct RecognitionConfig {
  int iterations = 3000;
  double lr = 0.02;       // Adam step size on Cs(0)
  int restarts = 8;       // per task: zero plus the (restarts - 1) best-fitting candidates
  void validate() const;  // throws std::invalid_argument
};

struct RecognitionResult {
  MatR<double> cs0;           // (E, Cs) best Cs(0) per task
  Vec<double> loss;           // (E) its eq. (7) error
  MatR<double> restart_loss;  // (E, R) best error reached by each restart
  MatR<double> restart_cs0;   // (E*R, Cs) each restart's starting point
  std::vector<int> best_restart;  // (E)
};

// candidates: (K, Cs) trained Cs(0) values (K may be 0: then every restart starts from zero
// jittered by a fixed pattern). progress(iteration, mean best error) is called every ~1 %.
RecognitionResult recognize(const Architecture& arch, const ParamsView<float>& p, const RecognitionTask& task,
                            const Eigen::Ref<const MatR<float>>& candidates, const RecognitionConfig& cfg,
                            const std::function<void(int, double)>& progress = {});

}  // namespace cslens::mtrnn
