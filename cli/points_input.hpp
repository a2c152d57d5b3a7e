// Shared input options of the analysis commands (pca, cluster, score, place, report):
//   --model model.h5            /cs0 [N, Cs] and /labels/* of an MTRNN checkpoint
//   --points P                  .npy, .csv/.tsv or file.h5:/group/name        (instead of --model)
//   --labels labels.csv         label columns (CSV/TSV with a header), one row per point
//   --by COLUMN                 the label column a command groups by
// and small JSON helpers shared by those commands.
#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "analysis/io.hpp"
#include "analysis/types.hpp"

namespace cslens::cli {

struct PointsInput {
  std::string model, points, labels;
};

struct LoadedPoints {
  std::string source;             // for messages
  analysis::Points x;             // (N, D)
  analysis::LabelTable labels;    // may be empty
  bool has_labels() const { return !labels.names.empty(); }
  // Labeling of one column; throws naming the known columns, or saying that no labels were given.
  analysis::Labeling factor(const std::string& column) const;
};

void add_points_options(CLI::App* cmd, PointsInput& in);
// Exactly one of --model / --points; label rows must match the points ("N points but M labels").
LoadedPoints load_input(const PointsInput& in);

// "FILE:COLUMN": a CSV/TSV column by header name, or an HDF5 dataset ("model.h5:/labels/tool",
// or "model.h5:tool" for /labels/tool); numeric label datasets are read as their decimal text.
std::vector<std::string> read_label_spec(const std::string& spec);

nlohmann::json to_json(const analysis::Points& m);     // [[row], ...]
nlohmann::json to_json(const Eigen::VectorXd& v);
nlohmann::json to_json(const Eigen::RowVectorXd& v);
// Labels present among {tool, object, action, effect} (in that order), else every column but "name".
std::vector<std::string> default_factors(const analysis::LabelTable& t);
std::vector<std::string> split_list(const std::string& s);  // "a,b" -> {a, b}

}  // namespace cslens::cli
