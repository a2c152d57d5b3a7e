// cslens simulate: record the 36 training tasks and the evaluation set in the simulated world.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "commands.hpp"
#include "core/eipl_layout.hpp"
#include "core/progress.hpp"
#include "world/robot.hpp"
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
  int threads = 0, play = 108, play_stride = 4, sequences = 0;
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

// OUT/sequences.h5: `n` episodes of random tools, objects, colours and placements (the play
// episodes' draws, with seed + 1) with every frame, recorded and written kSequencesPerPart at a
// time, so that memory holds one part whatever n is (a dataset larger than memory).
constexpr int kSequencesPerPart = 32;

void write_sequences(const world::WorldConfig& c, int n, int threads, const std::string& path, bool quiet) {
  const world::PlaySpec spec{n, 1, c.seed + 1};
  Dataset header = world::empty_dataset(c, "play");  // every frame: the world's steps and dt
  header.N = n;
  DatasetWriter out(path, header);
  Dataset rest;  // the labels of every sequence, kept to the end
  Progress bar("sequences", n, !quiet);
  for (int first = 0; first < n; first += kSequencesPerPart) {
    const Dataset part = world::simulate_play(c, spec, threads, first, std::min(kSequencesPerPart, n - first));
    out.write(first, part);
    rest.labels.append(part.labels);
    bar.update(first + part.N);
  }
  bar.finish();
  out.finish(rest);
}

void run(const SimulateOptions& o) {
  world::WorldConfig c = world::load_config(o.config);
  if (o.seed >= 0) c.seed = uint64_t(o.seed);
  int threads = o.threads > 0 ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  auto t0 = std::chrono::steady_clock::now();
  std::vector<world::Recording> train_recs, eval_recs;
  Dataset train = world::simulate_training(c, threads, &train_recs);
  if (train.N == 0)
    throw std::invalid_argument("the world config leaves no training task (check training_tools, training_objects, "
                                "actions and excluded); nothing was written");
  Dataset eval = world::simulate_evaluation(c, threads, &eval_recs);
  Dataset play;
  if (o.play > 0) play = world::simulate_play(c, {o.play, o.play_stride, c.seed}, threads);
  std::filesystem::create_directories(o.out);
  if (o.format == "hdf5" || o.format == "both" || o.format == "eipl") {
    write_dataset(o.out + "/world.h5", train);
    write_dataset(o.out + "/eval.h5", eval);
  }
  if (o.format == "eipl" || o.format == "both") {
    // EIPL's test/ is held-out data of the trained tasks (its early stopping selects on it): the
    // same tasks recorded again with the object placed anew (seeded, +-1 cm or the config's jitter).
    world::WorldConfig held = c;
    held.object_jitter = std::max(c.object_jitter, 0.01);
    held.seed = c.seed + 1;
    std::vector<world::Recording> test_recs;
    const Dataset test = world::simulate_training(held, threads, &test_recs);
    write_eipl(o.out + "/eipl", {{"train", &train}, {"test", &test}, {"eval", &eval}},
               world::Robot::nextage().joint_names());
    std::printf("EIPL layout: %s/eipl/{train,test,eval}, joint_bounds.npy, meta.json, labels.csv (test: the %d trained "
                "tasks recorded again with the object placed within %.1f cm)\n", o.out.c_str(), test.N,
                held.object_jitter * 100);
  }
  if (o.play > 0) write_dataset(o.out + "/play.h5", play);  // its presence means the job finished
  if (o.sequences > 0) write_sequences(c, o.sequences, threads, o.out + "/sequences.h5", o.quiet);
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
  if (o.sequences > 0) std::printf(", %s/sequences.h5 (%d sequences of %d frames)", o.out.c_str(), o.sequences, c.steps);
  std::printf(" in %.1f s\n", secs);
}

}  // namespace

void add_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  auto* sub = app.add_subcommand("simulate", "Record the 36 training tasks and the evaluation set in the simulated world");
  sub->add_option("--out", o->out, "Output directory (world.h5, eval.h5)")->capture_default_str();
  sub->add_option("--config", o->config, "World config JSON (default: the embedded one)")->check(CLI::ExistingFile);
  sub->add_option("--preview", o->preview, "Also write contact sheets (PNG) to this directory");
  sub->add_option("--format", o->format, "hdf5, eipl (also EIPL's layout in OUT/eipl) or both")
      ->check(CLI::IsMember({"hdf5", "eipl", "both"}))->capture_default_str();
  sub->add_option("--threads", o->threads, "Worker threads (default: all cores)");
  sub->add_option("--seed", o->seed, "Override the config's seed");
  sub->add_option("--play", o->play, "Play episodes with random tools and objects for the CAE (play.h5; 0: none)")
      ->capture_default_str()->check(CLI::Range(0, 100000));
  sub->add_option("--play-stride", o->play_stride, "Keep every n-th frame of a play episode")
      ->capture_default_str()->check(CLI::Range(1, 1000));
  sub->add_option("--sequences", o->sequences,
                  "Also record this many sequences of random tools, objects, colours and placements with every "
                  "frame (sequences.h5, written a part at a time: for datasets larger than memory)")
      ->capture_default_str()->check(CLI::Range(0, 10000000));
  sub->add_flag("--quiet", o->quiet, "Do not print the task tables");
  sub->callback([o] { run(*o); });
}

}  // namespace cslens::cli
