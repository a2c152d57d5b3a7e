// The verdict on a run: for every recognised sequence, what each kind of evidence says was
// detected (evidence.hpp), the combined detection, and whether it satisfies the paper's condition
// (Table II for experiments A and B, the generalised rule of rule.hpp for every other sequence).
//
// Combining: for each factor, the decided readings of the evidence kinds that see it vote (latent:
// all four; images: tool, object class, effect; motion: action; execution: effect, when testable).
// One label with the most votes is the detection ("agreed" when every vote was for it, else
// "majority"); a tie is "split" and no vote "undecided", and neither satisfies any condition.
// A detection satisfies the condition when its (tool, object class, action) is one of the acceptable
// combinations for the observed effect; the detected effect is reported beside it.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "verdict/evidence.hpp"
#include "verdict/rule.hpp"

namespace cslens::verdict {

struct Combined {
  std::string label;   // "" when split or undecided
  std::string status;  // agreed | majority | split | undecided
  int votes = 0, voters = 0;
};

struct SequenceInput {
  std::string name, set;           // set: "experiment" or "grid"
  std::string tool_in_hand;        // the trained tool like the one held (the unknown rake: rake)
  std::string performed_action, object, object_class, observed_effect;
  std::vector<Combination> acceptable, feasible;
  std::string acceptable_source;   // where the acceptable rows come from
};

struct SequenceVerdict {
  SequenceInput in;
  std::vector<Evidence> evidence;  // latent, images, motion, execution
  std::map<std::string, Combined> detected;
  bool satisfied = false;          // (tool, class, action) acceptable
  bool feasible_ok = false;        // ... feasible for the observed effect (the rule without least departure)
  bool effect_reproduced = false;  // the detected effect is the observed one
  std::map<std::string, double> agreement;  // kind -> share of its decided readings equal to the detection (-1: none)
  double distance_relative = 0;    // recognised Cs(0) to the nearest trained one / trained spacing
};

// Combines the evidence of one sequence (execution's testability follows the combined tool).
SequenceVerdict judge(const SequenceInput& in, Evidence latent, Evidence images, Evidence motion,
                      const std::optional<std::string>& executed, const std::string& executed_missing);

// How the trained Cs(0) hold the factors (paper Fig. 9 and beyond).
struct LatentStructure {
  double pull_purity = 0;       // k-means (k = 4) of the pull tasks against (tool, pull height)
  double pull_height_loo = 0;   // leave-one-out nearest-centroid accuracy of the pull height, pull tasks
  double pull_height_majority = 0;
  int pull_tasks = 0;
  nlohmann::json separation;    // per factor: loo_accuracy, majority, silhouette
};
LatentStructure latent_structure(const LatentSpace& s, const world::WorldConfig& c);

struct RunVerdict {
  std::string run;
  double prior_weight = 0, prior_sigma = 0;
  std::vector<SequenceVerdict> sequences;
  LatentStructure latent;
  bool table_ii_present = false;
  bool table_ii_derived = false;  // the generalised rule gives exactly Table II's rows for every experiment
  std::vector<std::string> notes;
};

// Reads the run directory (world.h5 or eval.h5 for the world, model.h5, cae.h5, recognized.h5, and
// when present recognized_grid.h5, executed.h5, executed_grid.h5). Throws figures::MissingInput
// naming a missing file and the command that makes it.
RunVerdict judge_run(const std::string& dir, int threads = 1);

// The detection grid's confusion per factor (tool, action, effect): {factor: {truth: {detected: n}}}.
nlohmann::json grid_confusion(const RunVerdict& v);
// Markdown tables of such a confusion, one per factor.
std::string confusion_markdown(const nlohmann::json& confusion);
nlohmann::json to_json(const RunVerdict& v);
std::string to_markdown(const RunVerdict& v);

}  // namespace cslens::verdict
