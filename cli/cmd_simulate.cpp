// cslens simulate: record the 36 training tasks and the evaluation set in the simulated world.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "commands.hpp"
#include "core/npy.hpp"
#include "render/composite.hpp"
#include "world/config.hpp"
#include "world/play.hpp"
#include "world/simulate.hpp"

namespace cslens::cli {

namespace {

struct SimulateOptions {
  std::string out = "runs/world";
  std::string config;
  std::string preview;
  std::string format = "hdf5";
  int threads = 0, play = 108, play_stride = 4;
  long seed = -1;
  bool quiet = false;
};

void print_table(const char* title, const std::vector<world::Recording>& recs) {
  std::printf("\n%s\n", title);
  std::printf("%3s  %-14s %-16s %-10s %-16s %7s %7s %6s %5s\n", "#", "tool", "object", "action", "effect", "dx[cm]",
              "dy[cm]", "tilt", "T[s]");
  for (size_t i = 0; i < recs.size(); ++i) {
    const auto& r = recs[i];
    std::printf("%3zu  %-14s %-16s %-10s %-16s %7.1f %7.1f %5.0f° %5.1f\n", i + 1, r.task.tool.c_str(),
                r.task.object.c_str(), r.task.action.c_str(), r.effect.effect.c_str(), r.effect.dx * 100,
                r.effect.dy * 100, r.effect.tilt_deg, r.motion_seconds);
  }
}

// (2, D): row 0 the minimum, row 1 the maximum of each joint over all sequences and steps.
std::vector<float> joint_bounds(const Dataset& d) {
  std::vector<float> bounds(2 * d.D);
  const size_t NT = size_t(d.N) * d.T;
  for (int j = 0; j < d.D; ++j) {
    float lo = 1e30f, hi = -1e30f;
    for (size_t i = 0; i < NT; ++i) {
      lo = std::min(lo, d.joints[i * d.D + j]);
      hi = std::max(hi, d.joints[i * d.D + j]);
    }
    bounds[j] = lo;
    bounds[d.D + j] = hi;
  }
  return bounds;
}

// EIPL's layout: images uint8 [N, T, H, W, C], joints float32 [N, T, D], joint_bounds float32
// [2, D] (the training set's, in both folders, as EIPL normalises test data with them).
void write_eipl(const std::string& dir, const Dataset& d, const std::vector<float>& bounds) {
  std::filesystem::create_directories(dir);
  const size_t N = d.N, T = d.T;
  npy::write_u8(dir + "/images.npy", d.images.data(), {N, T, size_t(d.H), size_t(d.W), size_t(d.C)});
  npy::write_f32(dir + "/joints.npy", d.joints.data(), {N, T, size_t(d.D)});
  npy::write_f32(dir + "/joint_bounds.npy", bounds.data(), {2, size_t(d.D)});
}

void write_preview(const std::string& path, const Dataset& d) {
  std::vector<render::SheetRow> rows;
  const int scale = 2;
  for (int n = 0; n < d.N; ++n) {
    render::SheetRow row;
    row.label = std::to_string(n + 1) + " " + d.labels.name[n] + ": " + d.labels.effect[n];
    for (int t : {0, d.T / 2, d.T - 1}) row.frames.push_back(render::to_bgr(d.frame(n, t), d.W, d.H, scale));
    rows.push_back(row);
  }
  for (size_t e = 0; e < d.experiment_name.size(); ++e) {
    render::SheetRow row;
    row.label = "goal of " + d.experiment_name[e];
    row.frames.push_back(render::to_bgr(d.goal_images.data() + e * d.frame_size(), d.W, d.H, scale));
    rows.push_back(row);
  }
  // Two sheets side by side would be wide; one column of rows, as a person scrolls it.
  render::write_png(path, render::contact_sheet(rows, {"t = 0", "t = " + std::to_string(d.T / 2), "t = " + std::to_string(d.T - 1)}, 400));
}

void run(const SimulateOptions& o) {
  world::WorldConfig c = world::load_config(o.config);
  if (o.seed >= 0) c.seed = uint64_t(o.seed);
  int threads = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  auto t0 = std::chrono::steady_clock::now();
  std::vector<world::Recording> train_recs, eval_recs;
  Dataset train = world::simulate_training(c, threads, &train_recs);
  Dataset eval = world::simulate_evaluation(c, threads, &eval_recs);
  Dataset play;
  if (o.play > 0) play = world::simulate_play(c, {o.play, o.play_stride, c.seed}, threads);
  std::filesystem::create_directories(o.out);
  if (o.format == "hdf5" || o.format == "both" || o.format == "eipl") {
    write_dataset(o.out + "/world.h5", train);
    write_dataset(o.out + "/eval.h5", eval);
  }
  if (o.format == "eipl" || o.format == "both") {
    const std::vector<float> bounds = joint_bounds(train);
    write_eipl(o.out + "/eipl/train", train, bounds);
    write_eipl(o.out + "/eipl/test", eval, bounds);
  }
  if (o.play > 0) write_dataset(o.out + "/play.h5", play);  // last: its presence means the job finished
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.quiet) {
    print_table("Training tasks (effects measured from the simulation):", train_recs);
    print_table("Evaluation set (unknown tool and objects):", eval_recs);
  }
  if (!o.preview.empty()) {
    std::filesystem::create_directories(o.preview);
    write_preview(o.preview + "/world_preview.png", train);
    write_preview(o.preview + "/eval_preview.png", eval);
    std::printf("\npreview: %s/world_preview.png, %s/eval_preview.png\n", o.preview.c_str(), o.preview.c_str());
  }
  std::printf("\nwrote %s/world.h5 (%d tasks) and %s/eval.h5 (%d tasks, %zu experiments)", o.out.c_str(), train.N,
              o.out.c_str(), eval.N, eval.experiment_name.size());
  if (o.play > 0) std::printf(", %s/play.h5 (%d play episodes, %d frames each)", o.out.c_str(), play.N, play.T);
  std::printf(" in %.1f s\n", secs);
}

}  // namespace

void add_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* sub = app.add_subcommand("simulate", "Record the 36 training tasks and the evaluation set in the simulated world");
  sub->add_option("--out", o->out, "Output directory (world.h5, eval.h5)")->capture_default_str();
  sub->add_option("--config", o->config, "World config JSON (default: the embedded one)")->check(CLI::ExistingFile);
  sub->add_option("--preview", o->preview, "Also write contact sheets (PNG) to this directory");
  sub->add_option("--format", o->format, "hdf5, eipl (also EIPL .npy files) or both")
      ->check(CLI::IsMember({"hdf5", "eipl", "both"}))->capture_default_str();
  sub->add_option("--threads", o->threads, "Worker threads (default: all cores)");
  sub->add_option("--seed", o->seed, "Override the config's seed");
  sub->add_option("--play", o->play, "Play episodes with random tools and objects for the CAE (play.h5; 0: none)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  sub->add_option("--play-stride", o->play_stride, "Keep every n-th frame of a play episode")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  sub->add_flag("--quiet", o->quiet, "Do not print the task tables");
  sub->callback([o] { run(*o); });
}

}  // namespace cslens::cli
