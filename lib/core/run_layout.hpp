// The run directory's layout, in one place: every file of a run, the stage (command) that makes
// it and the files it reads. `reproduce` runs these stages in this order (adding its seed, thread
// count and settings; a short stage may start beside another once the stages writing its `needs`
// have finished, so `needs` must name every file of the run a stage reads); `figures`, the verdict and the exports name the command that makes a
// missing file from here.
#pragma once
#include <string>
#include <vector>

namespace cslens {

struct RunStage {
  std::string name;               // "train-cae", "recognize-grid", ...
  std::vector<std::string> args;  // after "cslens", with the run's paths
  std::string output;             // the file (relative to the run) whose presence says it is done
  std::vector<std::string> also;  // other files it writes
  std::vector<std::string> needs; // files of the run it reads
  std::string stdout_to;          // relative file its standard output goes to ("" = none)
  // A training stage checkpoints into its output while it runs, so the output's presence does not
  // mean it finished: such a stage is always run, with --resume, and stops at once when finished.
  bool resumes = false;
  // It uses every core for minutes (the world's simulation, the trainings): `reproduce` runs it by
  // itself, its progress shown as it comes; the short stages after it may run side by side.
  bool alone = false;
};

// The stages of a run in `dir`, in order. `play`: whether the world has play episodes (play.h5,
// then also learned by the CAE).
std::vector<RunStage> run_stages(const std::string& dir, bool play = true);

// "cslens simulate --out runs/r" for the stage that writes `file` ("model.h5", "verdict.md",
// "figures/README.md", ...) into run directory `dir`; "cslens reproduce --out DIR" for a file no
// stage names.
std::string command_for(const std::string& file, const std::string& dir);

// "cslens a b" with arguments holding spaces or quotes quoted.
std::string command_line(const std::vector<std::string>& args);

}  // namespace cslens
