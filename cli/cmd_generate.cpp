// cslens generate: closed-loop generation from (IO(0), Cs(0)) with a trained MTRNN: of training
// sequences from their learned Cs(0), or of recognised experiments. Writes joint angles in radians
// and image features in raw CAE units, and frames decoded by the CAE when one is available.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "core/dataset.hpp"
#include "mtrnn/results_io.hpp"
#include "nn/codec.hpp"
#include "nn/quality.hpp"
#include "world/palette.hpp"

namespace cslens::cli {
namespace {

struct GenerateOptions {
  std::string model, out, recognized, cae, features, dataset, conv;
  std::vector<int> sequences;
  int steps = 0;
  int threads = 2;
  bool json = false;
};

// Frames (B, T, H, W, 3) of the generated features through the CAE's decoder.
void decode_frames(const std::string& cae, nn::ConvAlgorithm conv, int threads, mtrnn::Generated& g) {
  const nn::CaeCodec codec = nn::CaeCodec::load(cae, conv);
  if (codec.features() != g.F)
    throw std::runtime_error("CAE " + cae + " has " + std::to_string(codec.features()) + " features, the model " +
                             std::to_string(g.F));
  g.frames = codec.decode_u8(g.features.data(), long(g.B) * g.T, threads);  // the same frames for any thread count
  g.H = codec.config().height;
  g.W = codec.config().width;
}

constexpr long kMinObjectPixels = 3;  // fewer in the recording: the object counts as not visible

// The starting states: of the recognised experiments, or of training sequences seq (all of them
// when empty).
struct Start {
  mtrnn::MatR<double> cs0, io0;
  std::vector<std::string> names;
};

Start recognised_start(const GenerateOptions& o, const mtrnn::Checkpoint& ck) {
  if (!o.sequences.empty()) throw std::invalid_argument("give either --sequence or --recognized, not both");
  mtrnn::Recognized r = mtrnn::read_recognized(o.recognized);
  if (r.cs0.cols() != ck.arch.n_cs || r.io0.cols() != ck.arch.n_io)
    throw std::runtime_error(o.recognized + ": Cs(0) of " + std::to_string(r.cs0.cols()) + " and IO(0) of " +
                             std::to_string(r.io0.cols()) + " nodes do not fit the model " + o.model + " (Cs " +
                             std::to_string(ck.arch.n_cs) + ", IO " + std::to_string(ck.arch.n_io) + ")");
  return {std::move(r.cs0), std::move(r.io0), std::move(r.names)};
}

Start training_start(const std::vector<int>& seq, const mtrnn::Checkpoint& ck) {
  Start s;
  s.cs0.resize(long(seq.size()), ck.arch.n_cs);
  s.io0.resize(long(seq.size()), ck.arch.n_io);
  for (size_t k = 0; k < seq.size(); ++k) {
    if (seq[k] < 0 || seq[k] >= ck.S)
      throw std::invalid_argument("--sequence " + std::to_string(seq[k]) + " is not in [0, " + std::to_string(ck.S) + ")");
    s.cs0.row(long(k)) = ck.cs0().row(seq[k]).cast<double>();
    s.io0.row(long(k)) = ck.io0.row(seq[k]);
    s.names.push_back(ck.labels.name.empty() ? std::to_string(seq[k]) : ck.labels.name[seq[k]]);
  }
  return s;
}

// JSON has no inf/NaN: distances are null where unmeasurable, with the reason in a status array.
std::pair<nlohmann::json, nlohmann::json> distances_json(const std::vector<double>& v) {
  nlohmann::json err = nlohmann::json::array(), st = nlohmann::json::array();
  for (double x : v) {
    err.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
    st.push_back(std::isnan(x) ? "not visible in the recording" : std::isinf(x) ? "lost" : "ok");
  }
  return {err, st};
}

// --dataset: the object's centroid in each generated final frame against the recording's, beside
// the CAE's own share (its reconstruction of the recorded final frame), each also found by the
// object's colour as the CAE draws it (nn::object_centroid_shifts). Prints a line per sequence
// unless o.json; adds the figures to j.
void compare_final_frames(const GenerateOptions& o, const mtrnn::Checkpoint& ck, const mtrnn::Generated& g,
                          const std::string& cae, const std::vector<int>& seq, nlohmann::json& j) {
  if (!o.recognized.empty() || g.frames.empty())
    throw std::invalid_argument("--dataset compares decoded frames of training sequences: needs a CAE, not --recognized");
  const Dataset d = read_dataset(o.dataset);
  if (d.H != g.H || d.W != g.W || d.N < ck.S) throw std::runtime_error(o.dataset + ": not the model's training frames");
  const long fs = long(g.H) * g.W * 3;
  std::vector<uint8_t> finals(size_t(g.B) * fs), recorded(size_t(g.B) * fs);  // generated, recorded (B, H, W, 3)
  const world::Palette pal = world::palette_from(d, o.dataset);
  std::vector<std::vector<nn::Rgb>> scenes;
  for (int k = 0; k < g.B; ++k) {
    std::copy_n(g.frames.data() + (long(k) * g.T + g.T - 1) * fs, fs, finals.data() + long(k) * fs);
    std::copy_n(d.frame(seq[k], d.T - 1), fs, recorded.data() + long(k) * fs);
    auto it = pal.object.find(d.labels.object.at(seq[k]));
    scenes.push_back(it == pal.object.end() ? std::vector<nn::Rgb>() : pal.scene(d.labels.tool.at(seq[k]), it->second));
  }
  const nn::CaeCodec codec = nn::CaeCodec::load(cae, conv_algorithm(o.conv));
  const std::vector<float> code = codec.encode(recorded.data(), g.B);
  const std::vector<uint8_t> rec = codec.decode_u8(code.data(), g.B);  // the CAE's reconstruction
  auto shifts = [&](const std::vector<uint8_t>& other, const uint8_t* colour_from) {
    return nn::object_centroid_shifts(recorded.data(), other.data(), g.B, g.H, g.W, scenes, kMinObjectPixels, colour_from);
  };
  const std::vector<double> e = shifts(finals, nullptr), base = shifts(rec, nullptr);
  const std::vector<double> ec = shifts(finals, rec.data()), bc = shifts(rec, rec.data());
  double worst = 0;
  for (size_t k = 0; k < e.size(); ++k) {
    if (!std::isnan(e[k])) worst = std::max(worst, e[k]);
    if (!o.json)
      std::printf("%-32s final-frame object centroid error %.2f px (CAE reconstruction alone %.2f px); "
                  "by the CAE's object colour %.2f px (CAE alone %.2f px)\n",
                  g.names[k].c_str(), e[k], base[k], ec[k], bc[k]);
  }
  // (key prefix, suffix after "error"/"status", distances)
  for (const auto& [prefix, suffix, v] : {std::tuple{"", "", &e}, {"cae_reconstruction_", "", &base},
                                          {"", "_cae_colour", &ec}, {"cae_reconstruction_", "_cae_colour", &bc}}) {
    auto [err, st] = distances_json(*v);
    j[std::string(prefix) + "final_centroid_error" + suffix + "_px"] = err;
    j[std::string(prefix) + "final_centroid" + suffix + "_status"] = st;
  }
  j["max_final_centroid_error_px"] = worst;  // over the measured ones, +inf (null) if one was lost
}

// --features: each generated motion's RMSE against the recorded joints (from step 1 on).
void compare_joints(const GenerateOptions& o, const mtrnn::Checkpoint& ck, const mtrnn::Generated& g,
                    const std::vector<int>& seq, nlohmann::json& j) {
  if (!o.recognized.empty()) throw std::invalid_argument("--features compares training sequences, not --recognized");
  const mtrnn::TrainingData data = mtrnn::read_training_data(o.features, &ck.norm);
  const int T = std::min(g.T, data.T);
  std::vector<double> rmse;
  for (int k = 0; k < g.B; ++k) {
    double e = 0;
    for (int t = 1; t < T; ++t)
      for (int d = 0; d < g.D; ++d)
        e += std::pow(double(g.joints[(size_t(k) * g.T + t) * g.D + d]) - data.joints[(size_t(seq[k]) * data.T + t) * g.D + d], 2);
    rmse.push_back(std::sqrt(e / (double(T - 1) * g.D)));
    if (!o.json) std::printf("%-32s joint RMSE %.4f rad\n", g.names[k].c_str(), rmse.back());
  }
  j["joint_rmse_rad"] = rmse;
}

void run(const GenerateOptions& o) {
  const mtrnn::Checkpoint ck = mtrnn::load_checkpoint(o.model);
  const int T = o.steps > 0 ? o.steps : ck.T;
  std::vector<int> seq = o.sequences;  // the training sequences generated (all when none named)
  if (seq.empty() && o.recognized.empty())
    for (int n = 0; n < ck.S; ++n) seq.push_back(n);
  const Start s = o.recognized.empty() ? training_start(seq, ck) : recognised_start(o, ck);
  mtrnn::Generated g = mtrnn::generate_unscaled(ck, s.cs0, s.io0, T, s.names);
  std::string cae = o.cae.empty() ? ck.cae : o.cae;  // the model's CAE, found from the model's folder
  if (o.cae.empty() && !cae.empty() && !std::filesystem::is_regular_file(cae)) {  // say so, not quietly no frames
    std::fprintf(stderr, "cslens generate: no frames decoded: the CAE %s that %s records is not found; give --cae FILE\n",
                 cae.c_str(), o.model.c_str());
    cae.clear();
  }
  if (cae == "none") cae.clear();
  if (!cae.empty()) decode_frames(cae, conv_algorithm(o.conv), o.threads, g);
  mtrnn::write_generated(o.out, g, o.model, cae);
  nlohmann::json j = {{"out", o.out}, {"sequences", g.B}, {"steps", T}, {"frames", !g.frames.empty()}};
  if (!o.dataset.empty()) compare_final_frames(o, ck, g, cae, seq, j);
  if (!o.features.empty()) compare_joints(o, ck, g, seq, j);
  if (o.json)
    std::printf("%s\n", j.dump().c_str());
  else
    std::printf("generated %d sequences of %d steps%s; wrote %s\n", g.B, T, g.frames.empty() ? "" : " with frames",
                o.out.c_str());
}

}  // namespace

void add_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* c = app.add_subcommand("generate", "Closed-loop generation of images and motions from IO(0) and Cs(0)");
  c->add_option("--model", o->model, "model.h5 from train-mtrnn")->required();
  c->add_option("--out", o->out, "generated.h5 to write")->required();
  c->add_option("--sequence", o->sequences, "training sequence index (repeatable; default: all)");
  c->add_option("--recognized", o->recognized, "recognized.h5: generate each experiment from its recognised Cs(0)");
  c->add_option("--steps", o->steps, "steps to generate (default: the training length)");
  c->add_option("--cae", o->cae, "CAE checkpoint for decoding frames (default: the model's; 'none' to skip)");
  add_conv_option(c, &o->conv);
  c->add_option("--features", o->features, "features file of the training data: report joint RMSE per sequence");
  c->add_option("--dataset", o->dataset, "training dataset (world.h5): object centroid error of the decoded final frame");
  c->add_option("--threads", o->threads, "threads decoding the frames")->capture_default_str()->check(CLI::Range(1, 256));
  c->add_flag("--json", o->json, "print the summary as one JSON object");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
