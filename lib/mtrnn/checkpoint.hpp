// model.h5: a trained (or training) MTRNN, format "cslens-mtrnn" version 1. Layout, as h5py sees it:
//   /W      float64 [N, N]   w_ij (row i receives from column j); values exactly the float32 trained
//   /b      float64 [N]
//   /tau    float64 [N]      per-neuron time constants
//   /groups int32   [3]      IO, Cf, Cs sizes; root attr n_image = image nodes among IO (first ones)
//   /mask   uint8   [N, N]   1 = connection kept (all ones when training was unmasked)
//   /cs0    float64 [S, Cs]  each training sequence's learned Cs(0) (internal state u_cs(0))
//   /io0    float64 [S, IO]  each sequence's scaled IO at frame 0 (the start of generation)
//   /labels/{tool,object,action,effect,name}  strings [S]
//   /bounds/{features_min,features_max,joints_min,joints_max} float32, copied from the features file;
//      root attrs feature_range_lo/hi, joint_range_lo/hi
//   /train/adam_m, /train/adam_v float64 [P] (Adam moments, P = N*N + N + S*Cs), attr adam_t
//   /train/loss float64 [K, 2] (iteration, E of eq. (4)) every logged iteration
//   root attrs: format, format_version, steps (T), iteration, loss, features, cae, dataset, scalar
//      ("float32"), optimizer, lr, beta1, beta2, eps, mixing, clip_norm, init_scale, seed,
//      decay_begin, decay_end, lr_end, mixing_end, final_weight, cs0_l2, io0_noise, parts (trainer.hpp; absent in
//      older files: read as no final phase and plain eq. (4))
#pragma once
#include <string>
#include <vector>

#include "core/dataset.hpp"
#include "core/optim.hpp"
#include "mtrnn/trainer.hpp"
#include "mtrnn/training_data.hpp"

namespace cslens::mtrnn {

inline constexpr const char* kModelFormat = "cslens-mtrnn";
inline constexpr int kModelVersion = 1;

struct Checkpoint {
  Architecture arch;
  TrainConfig train;
  int S = 0, T = 0;             // training sequences, frames
  Vec<float> theta;             // [W | b | Cs(0)] as trainer.hpp
  MatR<double> io0;             // (S, IO)
  Labels labels;
  Normalisation norm;
  std::string features, cae, dataset;
  long iteration = 0;
  double loss = 0;
  AdamState<float> adam;
  std::vector<double> loss_log;  // (K, 2) flat: iteration, loss

  ParamsView<float> params() const { return ParamsView<float>(theta.data(), arch.N()); }
  Eigen::Map<const MatR<float>> cs0() const { return {theta.data() + param_count(arch), S, arch.n_cs}; }
  // Weights and Cs(0) in double for generation (exact copies of the float values).
  Vec<double> theta_double() const { return theta.cast<double>(); }
};

void save_checkpoint(const std::string& path, const Checkpoint& ck);  // atomic (AtomicFile)
// Throws std::runtime_error naming the file and the field or shape that is wrong.
Checkpoint load_checkpoint(const std::string& path);

// The trained points alone, for the analysis of the latent space: /cs0 and every /labels column,
// without the weights (a file written by write_trained_points holds only these). Read with the
// format and version checked, /cs0 2-D and finite, each label column one string per row.
struct TrainedPoints {
  MatR<double> cs0;                                                        // (S, Cs)
  std::vector<std::pair<std::string, std::vector<std::string>>> labels;  // column name -> (S), in file order
};
TrainedPoints read_trained_points(const std::string& path);
void write_trained_points(const std::string& path, const MatR<double>& cs0, const Labels& labels);  // atomic

// A checkpoint of the trainer's current state.
Checkpoint snapshot(const Trainer& tr, const TrainingData& data, const std::vector<double>& loss_log);

}  // namespace cslens::mtrnn
