#include "points_input.hpp"

#include <stdexcept>

#include "core/h5.hpp"

namespace cslens::cli {

using analysis::Points;

void add_points_options(CLI::App* cmd, PointsInput& in) {
  auto* m = cmd->add_option("--model", in.model, "MTRNN checkpoint: reads /cs0 and /labels/*");
  auto* p = cmd->add_option("--points", in.points, "points: file.npy, file.csv, file.tsv or file.h5:/group/name");
  m->excludes(p);
  cmd->add_option("--labels", in.labels, "label columns: CSV/TSV with a header, one row per point");
}

analysis::Labeling LoadedPoints::factor(const std::string& column) const {
  if (!has_labels())
    throw std::invalid_argument("no labels for " + source + ": give --labels labels.csv (or a --model with /labels)");
  return analysis::encode_labels(labels.column(column));
}

LoadedPoints load_input(const PointsInput& in) {
  if (in.model.empty() == in.points.empty())
    throw std::invalid_argument("give exactly one of --model model.h5 or --points FILE");
  LoadedPoints lp;
  if (!in.model.empty()) {
    analysis::ModelPoints m = analysis::load_model(in.model);
    lp.source = in.model;
    lp.x = std::move(m.points);
    lp.labels = std::move(m.labels);
  } else {
    lp.source = in.points;
    lp.x = analysis::load_points(in.points);
  }
  if (!in.labels.empty()) {
    lp.labels = analysis::load_label_table(in.labels);
    if (lp.labels.rows() != size_t(lp.x.rows()))
      throw std::invalid_argument(lp.source + " has " + std::to_string(lp.x.rows()) + " points but " + in.labels +
                                  " has " + std::to_string(lp.labels.rows()) + " label rows");
  }
  return lp;
}

std::vector<std::string> read_label_spec(const std::string& spec) {
  size_t p = spec.rfind(':');
  if (p == std::string::npos || p == 0 || p + 1 == spec.size())
    throw std::invalid_argument("'" + spec + "': expected FILE:COLUMN (e.g. labels.csv:tool or model.h5:/labels/tool)");
  std::string file = spec.substr(0, p), col = spec.substr(p + 1);
  auto ends = [&](const std::string& e) {
    return file.size() >= e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".h5") || ends(".hdf5")) {
    if (col[0] != '/') col = "/labels/" + col;
    H5::H5File f = h5::open_read(file);
    if (!h5::exists(f, col)) throw std::invalid_argument("unknown label dataset " + col + " in " + file);
    if (h5::is_string_dataset(f, col)) return h5::read_strings(f, col);
    h5::Shape shape;
    std::vector<int64_t> v = h5::read<int64_t>(f, col, &shape);
    if (shape.size() != 1) throw std::invalid_argument(file + ":" + col + " has shape " + h5::shape_str(shape) + "; labels must be 1-D");
    std::vector<std::string> out;
    for (auto x : v) out.push_back(std::to_string(x));
    return out;
  }
  return analysis::load_label_table(file).column(col);
}

nlohmann::json to_json(const Points& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::vector<double> r(m.cols());
    for (Eigen::Index j = 0; j < m.cols(); ++j) r[j] = m(i, j);
    a.push_back(r);
  }
  return a;
}
nlohmann::json to_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
nlohmann::json to_json(const Eigen::RowVectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

std::vector<std::string> default_factors(const analysis::LabelTable& t) {
  std::vector<std::string> out;
  for (const char* f : {"tool", "object", "action", "effect"})
    if (t.columns.count(f)) out.push_back(f);
  if (out.empty())
    for (const auto& n : t.names) if (n != "name") out.push_back(n);
  return out;
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  size_t b = 0;
  while (b <= s.size()) {
    size_t e = s.find(',', b);
    if (e == std::string::npos) e = s.size();
    if (e > b) out.push_back(s.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

}  // namespace cslens::cli
