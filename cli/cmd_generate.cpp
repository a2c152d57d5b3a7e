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
#include "scene_palette.hpp"

namespace cslens::cli {
namespace {

struct GenerateOptions {
  std::string model, out, recognized, cae, features, dataset, conv;
  std::vector<int> sequences;
  int steps = 0;
  bool json = false;
};

// Frames (B, T, H, W, 3) of the generated features through the CAE's decoder.
void decode_frames(const std::string& cae, nn::ConvAlgorithm conv, mtrnn::Generated& g) {
  const nn::CaeCodec codec = nn::CaeCodec::load(cae, conv);
  if (codec.features() != g.F)
    throw std::runtime_error("CAE " + cae + " has " + std::to_string(codec.features()) + " features, the model " +
                             std::to_string(g.F));
  g.frames = codec.decode_u8(g.features.data(), long(g.B) * g.T);
  g.H = codec.config().height;
  g.W = codec.config().width;
}

constexpr long kMinObjectPixels = 3;  // fewer in the recording: the object counts as not visible

// Mean colour of frame within 1.5 px of (cx, cy): the object's colour as that frame draws it.
nn::Rgb colour_around(const uint8_t* frame, int H, int W, double cx, double cy) {
  double sum[3] = {0, 0, 0};
  int count = 0;
  for (int y = std::max(0, int(cy) - 2); y <= std::min(H - 1, int(cy) + 2); ++y)
    for (int x = std::max(0, int(cx) - 2); x <= std::min(W - 1, int(cx) + 2); ++x) {
      if (std::hypot(x - cx, y - cy) > 1.5) continue;
      for (int c = 0; c < 3; ++c) sum[c] += frame[(long(y) * W + x) * 3 + c];
      ++count;
    }
  nn::Rgb out{0, 0, 0};
  for (int c = 0; c < 3; ++c) out[c] = uint8_t(std::lround(count ? sum[c] / count : 0));
  return out;
}

// Distance (px) between the object's centroid in the recorded final frame of training sequence
// seq[k] and in finals (K, H, W, 3); NaN where the object is not visible in the recording, +inf
// where the other frame lost it. With cae_colour (K, H, W, 3) the object is looked for in finals by
// the colour it has in cae_colour (the CAE's reconstruction of the recorded frame) around the
// recorded centroid instead of its true colour: a CAE that shifts an object's hue then no longer
// makes it "lost", and what remains is the position error.
std::vector<double> final_centroid_errors(const Dataset& d, const Palette& pal, const uint8_t* finals,
                                          const std::vector<int>& seq, const uint8_t* cae_colour = nullptr) {
  std::vector<double> err;
  const long fs = long(d.H) * d.W * 3;
  for (size_t k = 0; k < seq.size(); ++k) {
    const int n = seq[k];
    auto it = pal.object.find(d.labels.object.at(n));
    if (it == pal.object.end()) { err.push_back(NAN); continue; }
    std::vector<nn::Rgb> scene = pal.scene(d.labels.tool.at(n), it->second);
    const auto a = nn::palette_centroid(d.frame(n, d.T - 1), d.H, d.W, scene, 2);
    if (a.pixels < kMinObjectPixels) { err.push_back(NAN); continue; }
    if (cae_colour) scene[2] = colour_around(cae_colour + long(k) * fs, d.H, d.W, a.x, a.y);
    const auto b = nn::palette_centroid(finals + long(k) * fs, d.H, d.W, scene, 2);
    err.push_back(b.pixels == 0 ? INFINITY : std::hypot(a.x - b.x, a.y - b.y));
  }
  return err;
}

void run(const GenerateOptions& o) {
  const mtrnn::Checkpoint ck = mtrnn::load_checkpoint(o.model);
  const int T = o.steps > 0 ? o.steps : ck.T;
  mtrnn::MatR<double> cs0, io0;
  std::vector<std::string> names;
  if (!o.recognized.empty()) {
    if (!o.sequences.empty()) throw std::invalid_argument("give either --sequence or --recognized, not both");
    mtrnn::Recognized r = mtrnn::read_recognized(o.recognized);
    if (r.cs0.cols() != ck.arch.n_cs || r.io0.cols() != ck.arch.n_io)
      throw std::runtime_error(o.recognized + ": Cs(0) of " + std::to_string(r.cs0.cols()) + " and IO(0) of " +
                               std::to_string(r.io0.cols()) + " nodes do not fit the model " + o.model + " (Cs " +
                               std::to_string(ck.arch.n_cs) + ", IO " + std::to_string(ck.arch.n_io) + ")");
    cs0 = std::move(r.cs0);
    io0 = std::move(r.io0);
    names = std::move(r.names);
  } else {
    std::vector<int> seq = o.sequences;
    if (seq.empty())
      for (int n = 0; n < ck.S; ++n) seq.push_back(n);
    cs0.resize(long(seq.size()), ck.arch.n_cs);
    io0.resize(long(seq.size()), ck.arch.n_io);
    for (size_t k = 0; k < seq.size(); ++k) {
      if (seq[k] < 0 || seq[k] >= ck.S)
        throw std::invalid_argument("--sequence " + std::to_string(seq[k]) + " is not in [0, " +
                                    std::to_string(ck.S) + ")");
      cs0.row(long(k)) = ck.cs0().row(seq[k]).cast<double>();
      io0.row(long(k)) = ck.io0.row(seq[k]);
      names.push_back(ck.labels.name.empty() ? std::to_string(seq[k]) : ck.labels.name[seq[k]]);
    }
  }
  mtrnn::Generated g = mtrnn::generate_unscaled(ck, cs0, io0, T, names);
  std::string cae = o.cae.empty() ? ck.cae : o.cae;  // the model's CAE, found from the model's folder
  if (o.cae.empty() && !cae.empty() && !std::filesystem::is_regular_file(cae)) {  // say so, not quietly no frames
    std::fprintf(stderr, "cslens generate: no frames decoded: the CAE %s that %s records is not found; give --cae FILE\n",
                 cae.c_str(), o.model.c_str());
    cae.clear();
  }
  if (cae == "none") cae.clear();
  if (!cae.empty()) decode_frames(cae, conv_algorithm(o.conv), g);
  mtrnn::write_generated(o.out, g, o.model, cae);
  nlohmann::json j = {{"out", o.out}, {"sequences", g.B}, {"steps", T}, {"frames", !g.frames.empty()}};
  std::vector<int> seq = o.sequences;
  if (seq.empty())
    for (int n = 0; n < g.B; ++n) seq.push_back(n);
  if (!o.dataset.empty()) {
    if (!o.recognized.empty() || g.frames.empty())
      throw std::invalid_argument("--dataset compares decoded frames of training sequences: needs a CAE, not --recognized");
    const Dataset d = read_dataset(o.dataset);
    if (d.H != g.H || d.W != g.W || d.N < ck.S) throw std::runtime_error(o.dataset + ": not the model's training frames");
    const long fs = long(g.H) * g.W * 3;
    std::vector<uint8_t> finals(size_t(g.B) * fs);  // generated final frames (B, H, W, 3)
    for (int k = 0; k < g.B; ++k)
      std::copy_n(g.frames.data() + (long(k) * g.T + g.T - 1) * fs, fs, finals.data() + long(k) * fs);
    const Palette pal = palette_from(d, o.dataset);
    const std::vector<double> e = final_centroid_errors(d, pal, finals.data(), seq);
    // The CAE's own share: its reconstruction of each recorded final frame, all in one batch.
    const nn::CaeCodec codec = nn::CaeCodec::load(cae, conv_algorithm(o.conv));
    std::vector<uint8_t> recorded(size_t(g.B) * fs);  // recorded final frames (B, H, W, 3)
    for (int k = 0; k < g.B; ++k) std::copy_n(d.frame(seq[k], d.T - 1), fs, recorded.data() + long(k) * fs);
    const std::vector<float> code = codec.encode(recorded.data(), g.B);
    const std::vector<uint8_t> rec_frames = codec.decode_u8(code.data(), g.B);
    const std::vector<double> base = final_centroid_errors(d, pal, rec_frames.data(), seq);
    // The same with the object's colour as the CAE draws it (see final_centroid_errors).
    const std::vector<double> ec = final_centroid_errors(d, pal, finals.data(), seq, rec_frames.data());
    const std::vector<double> bc = final_centroid_errors(d, pal, rec_frames.data(), seq, rec_frames.data());
    double worst = 0;
    for (size_t k = 0; k < e.size(); ++k) {
      if (!std::isnan(e[k])) worst = std::max(worst, e[k]);
      if (!o.json)
        std::printf("%-32s final-frame object centroid error %.2f px (CAE reconstruction alone %.2f px); "
                    "by the CAE's object colour %.2f px (CAE alone %.2f px)\n",
                    g.names[k].c_str(), e[k], base[k], ec[k], bc[k]);
    }
    // JSON has no inf/NaN: errors are null where unmeasurable, with the reason in a status array.
    auto js = [](const std::vector<double>& v) {
      nlohmann::json err = nlohmann::json::array(), st = nlohmann::json::array();
      for (double x : v) {
        err.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
        st.push_back(std::isnan(x) ? "not visible in the recording" : std::isinf(x) ? "lost" : "ok");
      }
      return std::make_pair(err, st);
    };
    // (key prefix, suffix after "error"/"status", distances)
    for (const auto& [prefix, suffix, v] : {std::tuple{"", "", &e}, {"cae_reconstruction_", "", &base},
                                            {"", "_cae_colour", &ec}, {"cae_reconstruction_", "_cae_colour", &bc}}) {
      auto [err, st] = js(*v);
      j[std::string(prefix) + "final_centroid_error" + suffix + "_px"] = err;
      j[std::string(prefix) + "final_centroid" + suffix + "_status"] = st;
    }
    j["max_final_centroid_error_px"] = worst;  // over the measured ones, +inf (null) if one was lost
  }
  if (!o.features.empty()) {  // compare with the recorded sequences (training sequences only)
    if (!o.recognized.empty()) throw std::invalid_argument("--features compares training sequences, not --recognized");
    const mtrnn::TrainingData data = mtrnn::read_training_data(o.features, &ck.norm);
    std::vector<double> rmse;
    for (int k = 0; k < g.B; ++k) {
      const int n = seq[k];
      double e = 0;
      for (int t = 1; t < std::min(T, data.T); ++t)
        for (int d = 0; d < g.D; ++d)
          e += std::pow(double(g.joints[(size_t(k) * T + t) * g.D + d]) - data.joints[(size_t(n) * data.T + t) * g.D + d], 2);
      rmse.push_back(std::sqrt(e / (double(std::min(T, data.T) - 1) * g.D)));
      if (!o.json) std::printf("%-32s joint RMSE %.4f rad\n", g.names[k].c_str(), rmse.back());
    }
    j["joint_rmse_rad"] = rmse;
  }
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
  c->add_flag("--json", o->json, "print the summary as one JSON object");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
