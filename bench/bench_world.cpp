// Benchmark of the world: rendering throughput at 64x48 and the whole simulate job (36 training
// tasks + the evaluation set, simulated, rendered and written). Prints a JSON line at the end.
//
//   ./build/bench/bench_world [--threads 2] [--frames 4000] [--out /tmp/cslens-bench-world]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/dataset.hpp"
#include "render/renderer.hpp"
#include "world/config.hpp"
#include "world/scene.hpp"
#include "world/simulate.hpp"

using namespace cslens;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

int main(int argc, char** argv) {
  int threads = 2, frames = 4000;
  std::string out = "/tmp/cslens-bench-world";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
  }
  const world::WorldConfig& c = world::default_config();
  world::Robot robot = world::Robot::nextage();

  // Rendering: a full task scene (table, object, tool, arm) at the camera's size and supersampling.
  double fps[2];
  for (int ss : {1, c.camera.supersample}) {
    render::Renderer cam(c.camera.width, c.camera.height, ss);
    world::Joints q;
    q << 0.0, -0.3, -1.8, 0.0, 0.2, 0.0;
    const auto& obj = c.object("short box");
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    P.translation() = world::object_start(c, obj);
    std::vector<uint8_t> img(size_t(c.camera.width) * c.camera.height * 3);
    render::Scene scene = world::task_scene(c, robot, q, c.tool("rake"), obj, P);
    render::Camera camera = world::head_camera(c);
    for (int i = 0; i < 50; ++i) cam.render(scene, camera, img.data());  // warm-up
    auto t0 = Clock::now();
    for (int i = 0; i < frames; ++i) cam.render(scene, camera, img.data());
    fps[ss == 1 ? 0 : 1] = frames / since(t0);
  }
  std::printf("render 64x48, 1 thread: %.0f frames/s without supersampling, %.0f frames/s at %dx supersampling\n",
              fps[0], fps[1], c.camera.supersample);

  // The whole simulate job.
  auto t0 = Clock::now();
  Dataset train = world::simulate_training(c, threads);
  Dataset eval = world::simulate_evaluation(c, threads);
  double t_sim = since(t0);
  write_dataset(out + "/world.h5", train);
  write_dataset(out + "/eval.h5", eval);
  double t_all = since(t0);
  const int n_frames = (train.N + eval.N) * train.T;
  std::printf("simulate: %d + %d tasks (%d frames) on %d threads: %.2f s simulated and rendered, %.2f s with files\n",
              train.N, eval.N, n_frames, threads, t_sim, t_all);
  std::printf("{\"bench\": \"world\", \"threads\": %d, \"render_fps_ss1\": %.1f, \"render_fps_default\": %.1f, "
              "\"supersample\": %d, \"tasks\": %d, \"frames\": %d, \"simulate_seconds\": %.3f, \"total_seconds\": %.3f}\n",
              threads, fps[0], fps[1], c.camera.supersample, train.N + eval.N, n_frames, t_sim, t_all);
  return 0;
}
