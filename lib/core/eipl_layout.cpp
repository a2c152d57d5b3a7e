#include "core/eipl_layout.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/npy.hpp"
#include "core/text_file.hpp"

namespace cslens {
namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::vector<float> eipl_joint_bounds(const std::vector<const Dataset*>& sets) {
  if (sets.empty() || !sets[0]) throw std::invalid_argument("EIPL joint bounds: no data");
  const int D = sets[0]->D;
  std::vector<float> b(2 * D);
  std::fill(b.begin(), b.begin() + D, 1e30f);
  std::fill(b.begin() + D, b.end(), -1e30f);
  for (const Dataset* d : sets) {
    if (d->D != D) throw std::invalid_argument("EIPL joint bounds: the splits have different joint counts");
    for (size_t i = 0; i < size_t(d->N) * d->T; ++i)
      for (int j = 0; j < D; ++j) {
        b[j] = std::min(b[j], d->joints[i * D + j]);
        b[D + j] = std::max(b[D + j], d->joints[i * D + j]);
      }
  }
  return b;
}

void write_eipl(const std::string& dir, const std::vector<EiplSplit>& splits, const std::vector<std::string>& joint_names) {
  namespace fs = std::filesystem;
  if (splits.empty()) throw std::invalid_argument("EIPL layout: no splits");
  const Dataset& first = *splits[0].data;
  std::vector<const Dataset*> fitted;  // train and test: what EIPL's scripts compute the bounds on
  for (const auto& s : splits)
    if (s.name != "eval") fitted.push_back(s.data);
  const std::vector<float> bounds = eipl_joint_bounds(fitted);
  std::ostringstream labels;
  labels << "split,index,name,tool,object,action,effect\n";
  nlohmann::ordered_json meta{{"format", "cslens-eipl"},
                              {"format_version", 1},
                              {"image_size", {{"height", first.H}, {"width", first.W}}},
                              {"channels", first.C},
                              {"channel_order", "RGB"},
                              {"image_dtype", "uint8"},
                              {"image_range", {0, 255}},
                              {"images_layout", "[N, T, H, W, C]"},
                              {"joints_layout", "[N, T, D]"},
                              {"joint_names", joint_names},
                              {"joint_units", "rad"},
                              {"T", first.T},
                              {"dt", first.dt},
                              {"joint_bounds", "joint_bounds.npy [2, D]: per-joint min (row 0) and max (row 1) over train and test"},
                              {"model", {{"im_size", {first.H, first.W}}, {"joint_dim", first.D}}}};
  for (const auto& s : splits) {
    const Dataset& d = *s.data;
    if (d.H != first.H || d.W != first.W || d.C != first.C || d.D != first.D || d.T != first.T)
      throw std::invalid_argument("EIPL layout: split " + s.name + " has other frame, joint or step sizes than " +
                                  splits[0].name);
    const std::string sub = (fs::path(dir) / s.name).string();
    fs::create_directories(sub);
    const size_t N = d.N, T = d.T;
    npy::write_u8(sub + "/images.npy", d.images.data(), {N, T, size_t(d.H), size_t(d.W), size_t(d.C)});
    npy::write_f32(sub + "/joints.npy", d.joints.data(), {N, T, size_t(d.D)});
    meta["splits"][s.name] = {{"sequences", d.N}, {"source", s.name == "eval" ? "evaluation set (unknown tool and objects)" :
                                                             s.name == "test" ? "held-out recordings of the trained tasks" :
                                                                                "the trained tasks"}};
    for (int n = 0; n < d.N; ++n)
      labels << s.name << ',' << n << ',' << csv_field(d.labels.name[n]) << ',' << csv_field(d.labels.tool[n]) << ','
             << csv_field(d.labels.object[n]) << ',' << csv_field(d.labels.action[n]) << ','
             << csv_field(d.labels.effect[n]) << '\n';
  }
  npy::write_f32((fs::path(dir) / "joint_bounds.npy").string(), bounds.data(), {2, size_t(first.D)});
  write_text_file((fs::path(dir) / "labels.csv").string(), labels.str());
  write_text_file((fs::path(dir) / "meta.json").string(), meta.dump(1) + "\n");
}

}  // namespace cslens
