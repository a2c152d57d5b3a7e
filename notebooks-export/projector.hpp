// `cslens export projector`: TensorBoard's embedding projector format, as its plugin reads it
// (projector_config.pbtxt in a log directory, or the standalone projector's "Load" dialog).
//
//   tensors.tsv      trained and recognised Cs(0), one row each, tab-separated, no header
//   metadata.tsv     header row (several columns): name tool object action effect kind set
//                        detected_tool detected_object_class detected_action detected_effect condition
//   sprite.png       each row's final frame (recorded, or predicted for recognised points),
//                        padded to square thumbnails (never squashed), row-major in a square grid
//   steps_features.tsv   the F image features of every step of every sequence (generated, raw code)
//   steps_cf.tsv, steps_cs.tsv   the fast and slow context outputs of every step
//   steps_metadata.tsv   name kind set t __seq_next__ (the next step's row; empty on a last step),
//                        so the projector draws each sequence as a trajectory
//   projector_config.pbtxt   the four embeddings, paths relative to itself
#pragma once
#include <string>
#include <vector>

#include "notebooks-export/run_export.hpp"

namespace cslens::exports {

struct ProjectorOptions {
  int thumbnail = 0;  // square thumbnail side in px; 0: the frame's longer side
};

// Writes the files into out_dir (created); returns the paths written. Each file is atomic.
std::vector<std::string> write_projector(const RunExport& r, const std::string& out_dir, const ProjectorOptions& o = {});

}  // namespace cslens::exports
