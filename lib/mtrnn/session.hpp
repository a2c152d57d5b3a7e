// A training run with checkpoints: periodic atomic saves, resume that continues bit for bit, and
// divergence (a non-finite loss) reported as a status while the last good checkpoint stays on disk.
// Also the quality check of a trained model: closed-loop generation of every training sequence from
// its own Cs(0), compared with the recorded data in raw units (radians for joints).
//
// Dimension legend:  S = training sequences, T = frames, F = image features, D = joints.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "mtrnn/checkpoint.hpp"

namespace cslens::mtrnn {

struct SessionOptions {
  long iterations = 20000;        // total, counting those of a resumed checkpoint
  long checkpoint_every = 1000;   // 0: only at the end
  long log_every = 50;            // loss log period (iterations)
  std::string out;                // model.h5
  bool write = true;              // false: no checkpoint written (MPI ranks other than 0)
};

enum class SessionStatus { Finished, Diverged };

struct SessionResult {
  SessionStatus status = SessionStatus::Finished;
  long iteration = 0;             // iterations done
  double loss = 0;                // last finite loss
  long saved_iteration = -1;      // iteration of the checkpoint on disk (-1: none written)
};

// Copies a checkpoint's parameters, optimiser state and iteration into a trainer built for the same
// data; throws std::invalid_argument naming the first field that differs (shape or hyper-parameter).
void restore(Trainer& tr, const Checkpoint& ck);

// Runs until opts.iterations; progress(iteration, loss) after every step.
SessionResult run_session(Trainer& tr, const TrainingData& data, const SessionOptions& opts,
                          std::vector<double>& loss_log,
                          const std::function<void(long, double)>& progress = {});

struct GenerationQuality {
  std::vector<double> joint_rmse;    // (S) radians, over frames 1..T-1 and all joints
  std::vector<double> feature_rmse;  // (S) raw CAE units, over frames 1..T-1 and all features
  double max_joint_rmse = 0, mean_joint_rmse = 0;
};

// Generated IO (T*S, IO, step-major, scaled) of each sequence from (io0, Cs(0)) in double.
MatR<double> generate_sequences(const Checkpoint& ck, const Eigen::Ref<const MatR<double>>& cs0,
                                const Eigen::Ref<const MatR<double>>& io0, int T);
GenerationQuality generation_quality(const Checkpoint& ck, const TrainingData& data);

}  // namespace cslens::mtrnn
