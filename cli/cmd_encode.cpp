// cslens encode: a dataset's frames -> CAE features (raw tanh codes) plus the bounds the MTRNN uses
// to rescale features to [-1, 1] and joints to [-0.8, 0.8] (format "cslens-features" v1). The frames
// are read a few thousand at a time, so a dataset larger than memory is encoded in bounded memory.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "options.hpp"
#include "core/dataset.hpp"
#include "core/frame_source.hpp"
#include "nn/codec.hpp"
#include "nn/features.hpp"

namespace cslens::cli {
namespace {

struct EncodeOptions {
  std::string cae, data, out, bounds, conv;
  int threads = 2;
  bool json = false;
};

void run(const EncodeOptions& o) {
  require_input(o.data, "--dataset");
  const nn::CaeCodec codec = nn::CaeCodec::load(o.cae, conv_algorithm(o.conv));
  const Dataset d = read_dataset(o.data, /*with_images=*/false);  // the frames are read a window at a time
  nn::check_frame_shape(codec.config(), d.H, d.W, d.C, o.data);
  const DatasetFrames frames({o.data});
  nn::FeaturesFile ff;
  ff.N = d.N;
  ff.T = d.T;
  ff.F = codec.features();
  ff.D = d.D;
  ff.features = codec.encode(frames, o.threads);  // (N, T, F)
  ff.joints = d.joints;
  ff.cae = o.cae;
  ff.dataset = o.data;
  ff.labels = d.labels;
  if (o.bounds.empty()) {  // bounds of this (training) set
    nn::min_max(ff.features.data(), long(d.N) * d.T, ff.F, ff.bounds.features_min, ff.bounds.features_max);
    nn::min_max(ff.joints.data(), long(d.N) * d.T, ff.D, ff.bounds.joints_min, ff.bounds.joints_max);
  } else {
    ff.bounds = nn::read_bounds(o.bounds);
    if (int(ff.bounds.features_min.size()) != ff.F || int(ff.bounds.joints_min.size()) != ff.D)
      throw std::invalid_argument(o.bounds + ": its bounds have " + std::to_string(ff.bounds.features_min.size()) +
                                  " features and " + std::to_string(ff.bounds.joints_min.size()) + " joints, " +
                                  "this encoding has " + std::to_string(ff.F) + " and " + std::to_string(ff.D));
  }
  if (!d.experiment_name.empty()) {
    ff.experiment_name = d.experiment_name;
    ff.experiment_sequence = d.experiment_sequence;
    ff.goal_features = codec.encode(d.goal_images.data(), long(d.experiment_name.size()), o.threads);  // (E, F)
  }
  nn::write_features(o.out, ff);
  if (o.json) {
    nlohmann::json j = {{"out", o.out}, {"sequences", ff.N}, {"steps", ff.T}, {"features", ff.F}, {"joints", ff.D},
                        {"experiments", ff.experiment_name.size()}, {"features_min", ff.bounds.features_min},
                        {"features_max", ff.bounds.features_max}, {"bounds_from", o.bounds.empty() ? o.data : o.bounds}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::fprintf(stderr, "wrote %s: %d x %d frames -> %d features (bounds from %s)\n", o.out.c_str(), ff.N, ff.T,
                 ff.F, o.bounds.empty() ? "this dataset" : o.bounds.c_str());
  }
}

}  // namespace

void add_encode(CLI::App& app) {
  auto o = std::make_shared<EncodeOptions>();
  CLI::App* c = app.add_subcommand("encode", "Encode a dataset's frames to CAE features (features.h5)");
  c->add_option("--cae", o->cae, "CAE checkpoint from train-cae")->required();
  add_input(c, "--dataset", "--data", &o->data, "dataset (cslens-dataset HDF5)", true);
  c->add_option("--out", o->out, "features file to write")->required();
  c->add_option("--bounds", o->bounds, "reuse this features file's bounds (e.g. the training set's, for eval.h5)");
  c->add_option("--threads", o->threads, "threads")->capture_default_str()->check(CLI::Range(1, 256));
  add_conv_option(c, &o->conv);
  c->add_flag("--json", o->json, "print a JSON summary on stdout");
  c->callback([o]() { run(*o); });
}

}  // namespace cslens::cli
