// What the three exports (notebook, projector, HTML explorer) show of a run directory, gathered once:
// every Cs(0), trained and recognised, with its labels, frames and state trajectory, and the PCA
// bases of the figures. A part whose file the run lacks is left out with a note naming the file and
// the command that makes it (RunExport::notes); only model.h5 is required.
//
// Dimension legend: T = steps, H x W x 3 = camera frame, F = image features, S = shown steps,
//                   Cs / Cf = slow / fast context nodes, C = principal components.
#pragma once
#include <string>
#include <vector>

#include "analysis/pca.hpp"
#include "figures/run_dir.hpp"

namespace cslens::exports {

// One point of the Cs(0) space and the sequence the MTRNN generates from it.
struct Sequence {
  std::string name, tool, object, action, effect;  // the task performed (trained: its labels)
  std::string kind;    // "trained" | "recognised"
  std::string set;     // "trained" | "experiment" (recognized.h5) | "grid" | "validation"
  std::string source;  // file the Cs(0) came from, relative to the run
  // The verdict's detection ("" without verdict.json, or for trained points).
  std::string detected_tool, detected_object_class, detected_action, detected_effect, condition;
  std::vector<double> cs0;          // (Cs) internal state u_cs(0)
  std::vector<uint8_t> goal;        // (H, W, 3) recorded final frame (trained, grid, validation) or goal image
  std::vector<uint8_t> frames;      // (S, H, W, 3) at RunExport::steps: recorded (trained) or predicted
  bool frames_predicted = false;    // frames decoded by the CAE from the generated features
  std::vector<float> features;      // (T, F) generated image features, raw CAE code
  std::vector<float> cf, cs;        // (T, Cf), (T, Cs) generated context outputs y = tanh(u)
  std::vector<double> cs_u;         // (T, Cs) slow context internal state u (row 0 = cs0)
};

struct Basis {  // a PCA of trained Cs(0), as the figures fit it (scikit-learn's, sign rule "component")
  std::string name, title;      // "pull" (Fig. 9's: the pull tasks), "all"
  analysis::Pca pca;
  analysis::Points scores;      // (points, C) every Sequence's Cs(0)
  std::vector<analysis::Points> trajectory;  // per Sequence (T, C): its u_cs(t) in this basis
};

struct RunExport {
  std::string dir;              // the run directory as given
  int T = 0, H = 0, W = 0, F = 0, n_cf = 0, n_cs = 0;
  double dt = 0.1;
  std::vector<int> steps;       // (S) steps of Sequence::frames
  std::vector<Sequence> seqs;   // trained first, then each recognised set
  std::vector<Basis> bases;     // "pull" (when there are 2 or more pull tasks), then "all"
  std::vector<std::string> notes;  // parts left out: "<file> is missing; make it with: <command>"
  int count(const std::string& kind) const;
};

struct GatherOptions {
  std::vector<int> steps;  // frames to show; empty: 8 evenly spaced from 0 to T-1
  int threads = 1;         // CAE decoding
};

// Throws figures::MissingInput when model.h5 is missing, std::runtime_error for unreadable files.
RunExport gather(const figures::RunDir& run, const GatherOptions& o = {});

// The toolkit's categorical palettes for the factors, colour-blind safe (Okabe and Ito's eight,
// then Paul Tol's muted), assigned to labels in sorted order: "#rrggbb".
std::vector<std::string> categorical_palette(size_t n);

}  // namespace cslens::exports
