// A synthetic run directory with the layouts the stages write (world.h5 and eval.h5 as
// `cslens simulate`, model.h5 /cs0 + /labels, recognized.h5 with /generated/joints, generated.h5
// with /frames), for tests and the benchmark while real model outputs do not exist yet.
// Cs(0) values are clustered by (action, tool) so that Fig. 9 has structure to show.
#pragma once
#include <cstdint>
#include <string>

namespace cslens::figures {

struct SyntheticRunOptions {
  int T = 144;          // steps of every sequence (with world false: those of the run's world.h5)
  bool world = true;    // world.h5 and eval.h5 (false: the directory already holds real ones, read)
  bool model = true;    // model.h5
  bool recognized = true;
  bool generated = true;
  int cs = 6;           // slow context size
  uint64_t seed = 1;
};

void write_synthetic_run(const std::string& dir, const SyntheticRunOptions& o);

}  // namespace cslens::figures
