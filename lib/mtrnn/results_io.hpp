// Files the MTRNN commands write besides model.h5 (all atomic, HDF5, row-major as h5py sees them).
//
// The one home of these two formats: every command, figure and export reads and writes them here.
//
// recognized.h5, format "cslens-recognition" version 1 (E = experiments, R = restarts):
//   /cs0 float64 [E, Cs]   recognised Cs(0);  /loss float64 [E]  its eq. (7) error
//   /experiments/name strings [E], /experiments/sequence int32 [E] (sequence of the eval file
//      giving IO(0)), /io0 float64 [E, IO] scaled IO(0) used
//   /restarts/loss float64 [E, R] (best error of each restart), /restarts/start float64 [E, R, Cs],
//   /restarts/best int32 [E]
//   /generated/{io float64 [E, T, IO] scaled, features float32 [E, T, F] raw, joints float32 [E, T, D] rad}
//   root attrs: model, eval, iterations, lr, lr_end, prior_weight, prior_sigma, steps, targets,
//   leave_one_out
// generated.h5, format "cslens-generation" version 1 (B = generated sequences):
//   /names strings [B], /cs0 float64 [B, Cs], /io0 float64 [B, IO]
//   /io float64 [B, T, IO] scaled node values; /features float32 [B, T, F] raw CAE code;
//   /joints float32 [B, T, D] radians; /frames uint8 [B, T, H, W, 3] when decoded by the CAE
//   root attrs: model, cae ("" when not decoded), steps
#pragma once
#include <string>
#include <vector>

#include "mtrnn/checkpoint.hpp"
#include "mtrnn/recognition.hpp"

namespace cslens::mtrnn {

inline constexpr const char* kRecognitionFormat = "cslens-recognition";
inline constexpr const char* kGenerationFormat = "cslens-generation";

struct Generated {
  int B = 0, T = 0, F = 0, D = 0, H = 0, W = 0;
  std::vector<std::string> names;  // (B)
  MatR<double> cs0, io0;           // (B, Cs), (B, IO)
  std::vector<double> io;          // (B, T, IO) scaled
  std::vector<float> features;     // (B, T, F) raw
  std::vector<float> joints;       // (B, T, D) radians
  std::vector<uint8_t> frames;     // (B, T, H, W, 3) or empty
};

// Closed-loop generation of B sequences from (io0, cs0) with the checkpoint's weights (double),
// unscaled with its bounds.
Generated generate_unscaled(const Checkpoint& ck, const MatR<double>& cs0, const MatR<double>& io0, int T,
                            std::vector<std::string> names);

void write_generated(const std::string& path, const Generated& g, const std::string& model, const std::string& cae);
// generated.h5 read back, frames included when present. Throws std::runtime_error naming the file
// and the field or shape that is wrong (format and version, row counts, finiteness).
struct GeneratedFile {
  Generated g;
  std::string model, cae;  // the sources it records, as paths from here (core/paths.hpp)
};
GeneratedFile read_generated(const std::string& path);

// recognized.h5 as the verdict and the exports read it: names, sequences, Cs(0), errors and the
// generated sequence. Throws std::runtime_error naming the file and the field or shape that is wrong.
struct Recognized {
  std::vector<std::string> names;  // (E)
  std::vector<int> sequence;       // (E) evaluation sequence giving IO(0)
  MatR<double> cs0;                // (E, Cs)
  MatR<double> io0;                // (E, IO) scaled IO(0) the generation started from
  std::vector<double> loss, prior; // (E) eq. (7) error, prior term
  int T = 0, F = 0, D = 0;
  std::vector<float> features;     // (E, T, F) raw CAE code
  std::vector<float> joints;       // (E, T, D) radians
  double prior_weight = 0, prior_sigma = 0;
  std::string targets;             // "experiments" or "recorded" (the detection grid)
};
Recognized read_recognized(const std::string& path);

// What recognized.h5 records of the run that made it (root attributes).
struct RecognitionRun {
  std::string model, eval, targets = "experiments";
  long iterations = 0;
  double lr = 0, lr_end = 0, prior_weight = 0;
  bool leave_one_out = false;
};
// Writes recognized.h5 atomically: the result of recognize_batch for the tasks `names` (starting
// from evaluation sequences `sequence`, scaled IO(0) rows `io0`) and the generation from it.
void write_recognized(const std::string& path, const std::vector<std::string>& names, const std::vector<int>& sequence,
                      const RecognitionResult& r, const Generated& g, const MatR<float>& io0, const RecognitionRun& run);

// The "format" root attribute of an HDF5 file ("" when it has none); throws when it is not HDF5.
std::string format_of(const std::string& path);

}  // namespace cslens::mtrnn
