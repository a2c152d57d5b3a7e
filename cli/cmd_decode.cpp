// cslens decode: CAE features -> frames. With --compare (or --dataset, which encodes a dataset first)
// it also measures the reconstruction: PSNR, and per object the distance between the object's
// pixel centroid (found by colour) in the original and in the reconstruction; --grid writes a PNG
// of originals beside reconstructions.
#include <cmath>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "core/dataset.hpp"
#include "core/h5.hpp"
#include "nn/codec.hpp"
#include "nn/features.hpp"
#include "nn/frames_file.hpp"
#include "nn/quality.hpp"
#include "render/png.hpp"
#include "world/palette.hpp"

namespace cslens::cli {
namespace {

struct DecodeOptions {
  std::string cae, features, data, compare, out, grid, conv;
  int threads = 2, grid_rows = 12, min_pixels = 3;
  bool json = false;
};

nlohmann::json measure(const Dataset& d, const std::vector<uint8_t>& rec, const DecodeOptions& o,
                       const std::string& path) {
  const long M = long(d.N) * d.T, fs = long(d.H) * d.W * d.C;
  double sse = 0, psnr_sum = 0;
  for (long i = 0; i < M; ++i) {
    const double mse = nn::mse_u8(d.images.data() + i * fs, rec.data() + i * fs, fs);
    sse += mse;
    psnr_sum += nn::psnr_from_mse(mse);
  }
  nlohmann::json j = {{"frames", M}, {"mse", sse / double(M)}, {"psnr_db", nn::psnr_from_mse(sse / double(M))},
                      {"mean_frame_psnr_db", psnr_sum / double(M)}};
  if (!nlohmann::json::parse(d.config_json, nullptr, false).contains("objects")) {
    j["objects"] = nlohmann::json::object();  // no colours to find objects by
    return j;
  }
  const world::Palette pal = world::palette_from(d, path);
  std::map<std::string, std::vector<double>> err;  // per object: centroid distances (px)
  std::map<std::string, long> missing;
  for (int n = 0; n < d.N; ++n) {
    const std::string& name = d.labels.object.at(n);
    auto it = pal.object.find(name);
    if (it == pal.object.end()) continue;
    const std::vector<nn::Rgb> scene = pal.scene(d.labels.tool.at(n), it->second);
    for (int t = 0; t < d.T; ++t) {
      const long i = long(n) * d.T + t;
      const auto a = nn::palette_centroid(d.images.data() + i * fs, d.H, d.W, scene, 2);
      if (a.pixels < o.min_pixels) continue;  // not visible in the original
      const auto b = nn::palette_centroid(rec.data() + i * fs, d.H, d.W, scene, 2);
      if (b.pixels == 0) {
        ++missing[name];
        err[name].push_back(INFINITY);  // lost: counts against the median
      } else {
        err[name].push_back(std::hypot(a.x - b.x, a.y - b.y));
      }
    }
  }
  nlohmann::json objs = nlohmann::json::object();
  for (auto& [name, e] : err)
    objs[name] = {{"visible_frames", e.size()}, {"lost_frames", missing[name]},
                  {"median_centroid_error_px", nn::median(e)}};
  j["objects"] = objs;
  return j;
}

void write_grid(const std::string& path, const Dataset* orig, const std::vector<uint8_t>& rec, int N, int T, int H,
                int W, int rows) {
  const int steps[] = {0, T / 4, T / 2, 3 * T / 4, T - 1};
  const int cols = orig ? 2 : 1, gap = 2, R = std::min(rows, N);
  cv::Mat grid(R * (H + gap), 5 * (cols * W + gap), CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < R; ++r) {
    const int n = R > 1 ? int(std::lround(double(r) * (N - 1) / (R - 1))) : 0;
    for (int s = 0; s < 5; ++s) {
      const long i = long(n) * T + steps[s];
      for (int c = 0; c < cols; ++c) {
        const uint8_t* src = (c == 0 && orig) ? orig->images.data() + i * H * W * 3 : rec.data() + i * H * W * 3;
        cv::Mat rgb(H, W, CV_8UC3, const_cast<uint8_t*>(src)), bgr;
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        bgr.copyTo(grid(cv::Rect(s * (cols * W + gap) + c * W, r * (H + gap), W, H)));
      }
    }
  }
  cv::Mat big;
  cv::resize(grid, big, cv::Size(), 3, 3, cv::INTER_NEAREST);
  render::write_png(path, big);  // atomic, its folder made if missing
}

void run(const DecodeOptions& o) {
  if (o.features.empty() == o.data.empty()) throw std::invalid_argument("give exactly one of --features and --dataset");
  const nn::CaeCodec codec = nn::CaeCodec::load(o.cae, conv_algorithm(o.conv));
  const nn::CaeConfig& c = codec.config();
  int N = 0, T = 0;
  std::vector<float> f;
  std::unique_ptr<Dataset> ref;
  const std::string compare = !o.compare.empty() ? o.compare : o.data;
  if (!compare.empty()) {
    ref = std::make_unique<Dataset>(read_dataset(compare));
    nn::check_frame_shape(c, ref->H, ref->W, ref->C, compare);
  }
  if (!o.features.empty()) {
    nn::FeaturesFile ff = nn::read_features(o.features);
    if (ff.F != codec.features())
      throw std::invalid_argument(o.features + ": has " + std::to_string(ff.F) + " features, the CAE " +
                                  std::to_string(codec.features()));
    N = ff.N, T = ff.T, f = std::move(ff.features);
    if (ref && (ref->N != N || ref->T != T))
      throw std::invalid_argument(compare + " has " + std::to_string(ref->N) + " x " + std::to_string(ref->T) +
                                  " frames, " + o.features + " " + std::to_string(N) + " x " + std::to_string(T));
  } else {
    N = ref->N, T = ref->T;
    f = codec.encode(ref->images.data(), long(N) * T, o.threads);
  }
  const std::vector<uint8_t> rec = codec.decode_u8(f.data(), long(N) * T, o.threads);  // (N, T, H, W, C)
  if (!o.out.empty()) {
    nn::FramesFile fr;
    fr.N = N, fr.T = T, fr.H = c.height, fr.W = c.width, fr.C = c.channels;
    fr.images = rec;
    fr.cae = o.cae;
    fr.source = o.features.empty() ? o.data : o.features;
    nn::write_frames(o.out, fr);
  }
  if (!o.grid.empty()) write_grid(o.grid, ref.get(), rec, N, T, c.height, c.width, o.grid_rows);
  nlohmann::json j = {{"frames", long(N) * T}};
  if (ref) j = measure(*ref, rec, o, compare);
  if (o.json) {
    std::printf("%s\n", j.dump().c_str());
  } else if (ref) {
    std::printf("%ld frames: PSNR %.2f dB (mean per frame %.2f dB)\n", long(N) * T, j["psnr_db"].get<double>(),
                j["mean_frame_psnr_db"].get<double>());
    for (auto& [name, v] : j["objects"].items())
      std::printf("  %-16s median centroid error %.2f px over %ld visible frames (%ld lost)\n", name.c_str(),
                  v["median_centroid_error_px"].get<double>(), v["visible_frames"].get<long>(),
                  v["lost_frames"].get<long>());
  }
}

}  // namespace

void add_decode(CLI::App& app) {
  auto o = std::make_shared<DecodeOptions>();
  CLI::App* c = app.add_subcommand("decode", "Decode CAE features to frames; measure reconstructions");
  c->add_option("--cae", o->cae, "CAE checkpoint from train-cae")->required();
  c->add_option("--features", o->features, "features file (from cslens encode) to decode");
  add_input(c, "--dataset", "--data", &o->data, "dataset to encode and decode (a round trip through the CAE)", false);
  c->add_option("--compare", o->compare, "dataset holding the original frames (default: --dataset)");
  c->add_option("--out", o->out, "frames file to write (cslens-frames: /images uint8 [N, T, H, W, C])");
  c->add_option("--grid", o->grid, "PNG of originals beside reconstructions at five time steps");
  c->add_option("--grid-rows", o->grid_rows, "sequences in the grid")->capture_default_str();
  c->add_option("--min-pixels", o->min_pixels, "object pixels that make it visible in an original")
      ->capture_default_str();
  c->add_option("--threads", o->threads, "threads")->capture_default_str()->check(CLI::Range(1, 256));
  add_conv_option(c, &o->conv);
  c->add_flag("--json", o->json, "print the measurements as JSON on stdout");
  c->callback([o]() { run(*o); });
}

}  // namespace cslens::cli
