// `cslens figures --run DIR --out OUT`: the whole figure set of a run directory, one figure per
// entry of the registry (registry.hpp). A figure whose
// inputs a run lacks is skipped with the reason (the missing file and the command that makes it);
// a figure that can use model outputs but runs without them says what it drew instead.
#pragma once
#include <string>
#include <vector>

#include "figures/figures.hpp"
#include "figures/run_dir.hpp"

namespace cslens::figures {

struct FigureSetOptions {
  std::string steps = "20,40,60,80,100,120,143";        // Fig. 6, overlays, frame comparisons
  std::string transition_steps = "0,20,40,60,80,100,120,143";
  std::string components = "1,4,6";
  std::string joints_experiment = "A_X";                 // Fig. 5
  std::vector<std::string> rows;                         // Fig. 6 rows (default: A_X, B_X, B_Y, the rest)
  std::string fig7_experiment = "A_X", fig8_experiment = "B_Y";
  int scale = 3;                                         // Fig. 6 upscaling
  int transition_width = 400;
  bool svg = true;
  bool pull_only = true;
  double altitude = 24, azimuth = 38;                    // Fig. 9 3-D view (degrees)
};

struct FigureOutcome {
  std::string figure;
  std::string caption;             // from the registry (registry.hpp)
  std::vector<std::string> files;  // empty when skipped
  std::string skipped;             // why, naming the missing file and its command
  std::string failed;              // an error while making it (the other figures are still made)
  std::string note;                // e.g. "trained data only: <missing file> ..."
  double seconds = 0;
};

// Throws std::invalid_argument for out-of-range steps or components or unknown experiments (before
// writing anything), std::runtime_error for unreadable world.h5 / eval.h5. An error inside one
// figure (e.g. a file of the wrong shape) is reported in its outcome's `failed`.
std::vector<FigureOutcome> make_figures(const RunDir& run, const std::string& out_dir, const FigureSetOptions& o);

}  // namespace cslens::figures
