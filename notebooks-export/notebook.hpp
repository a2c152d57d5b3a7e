// `cslens export notebook`: an nbformat 4.5 notebook of a run. A markdown cell per result (the
// verdict, the cluster metrics, the placement) and code cells that open the run's HDF5 files with
// h5py and re-plot each figure of `cslens figures` with matplotlib. Outputs are pre-filled with the
// toolkit's own PNGs (figures/), so the notebook reads well unexecuted; executing it redraws every
// plot from the data. Paths are relative to the notebook's folder; cell ids are deterministic, so
// the same run gives the same file byte for byte.
#pragma once
#include <string>
#include <vector>

#include "figures/run_dir.hpp"

namespace cslens::exports {

struct NotebookOptions {
  std::string out;                                     // default: <run>/report.ipynb
  std::string components = "1,4,6";                    // Fig. 9's axes
  std::vector<int> steps = {20, 40, 60, 80, 100, 120, 143};  // Fig. 6 columns (clamped to T - 1)
  std::vector<int> transition_steps = {0, 20, 40, 60, 80, 100, 120, 143};
};

struct NotebookResult {
  std::string path;
  int cells = 0;
  std::vector<std::string> left_out;  // "<part>: <file> is missing; make it with: <command>"
};

// The notebook's JSON text (what write_notebook writes); `notebook_dir` is where it will live.
std::string notebook_json(const figures::RunDir& run, const std::string& notebook_dir, const NotebookOptions& o,
                          NotebookResult* result = nullptr);
NotebookResult write_notebook(const figures::RunDir& run, const NotebookOptions& o);

}  // namespace cslens::exports
