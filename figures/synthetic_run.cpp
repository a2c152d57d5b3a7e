#include "figures/synthetic_run.hpp"

#include <cmath>
#include <filesystem>
#include <random>

#include "core/dataset.hpp"
#include "core/h5.hpp"
#include "mtrnn/checkpoint.hpp"
#include "mtrnn/results_io.hpp"
#include "world/config.hpp"
#include "world/simulate.hpp"

namespace cslens::figures {
namespace {

// Frames: the table colour with a square that moves with t, its colour set by the sequence.
void fill_sequence(Dataset& d, int n, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> c(30, 220);
  const uint8_t r = uint8_t(c(rng)), g = uint8_t(c(rng)), b = uint8_t(c(rng));
  for (int t = 0; t < d.T; ++t) {
    uint8_t* f = d.frame(n, t);
    const int x0 = 4 + (t * 40) / std::max(1, d.T - 1), y0 = 10 + n % 20;
    for (int y = 0; y < d.H; ++y)
      for (int x = 0; x < d.W; ++x) {
        uint8_t* p = f + (size_t(y) * d.W + x) * 3;
        const bool sq = x >= x0 && x < x0 + 12 && y >= y0 && y < y0 + 10;
        p[0] = sq ? r : 205, p[1] = sq ? g : 189, p[2] = sq ? b : 158;
      }
    float* q = d.joints.data() + (size_t(n) * d.T + t) * 6;
    for (int j = 0; j < 6; ++j) q[j] = float(0.3 * std::sin(0.04 * t + j + 0.1 * n));
    float* p = d.object_pose.data() + (size_t(n) * d.T + t) * 7;
    p[0] = 0.66f - 0.001f * t, p[1] = -0.26f, p[2] = 0.02f, p[3] = p[4] = p[5] = 0, p[6] = 1;
  }
}

Dataset make_set(const std::vector<world::TaskSpec>& tasks, int T, std::mt19937_64& rng) {
  Dataset d;
  d.N = int(tasks.size()), d.T = T, d.H = 48, d.W = 64;
  d.images.assign(size_t(d.N) * T * d.frame_size(), 0);
  d.joints.assign(size_t(d.N) * T * 6, 0);
  d.object_pose.assign(size_t(d.N) * T * 7, 0);
  d.config_json = world::default_config().json;
  for (int n = 0; n < d.N; ++n) {
    d.labels.tool.push_back(tasks[n].tool), d.labels.object.push_back(tasks[n].object);
    d.labels.action.push_back(tasks[n].action), d.labels.effect.push_back("does not move");
    d.labels.name.push_back(world::task_name(tasks[n]));
    fill_sequence(d, n, rng);
  }
  return d;
}

// The evaluation set of config c with its experiments (each the last task of its object and
// action), their goal images and the expected rows.
Dataset make_evaluation_set(const world::WorldConfig& c, int T, std::mt19937_64& rng) {
  Dataset eval = make_set(c.evaluation_tasks(), T, rng);
  eval.kind = "evaluation";
  for (auto& e : c.experiments) {
    eval.experiment_name.push_back(e.name);
    int seq = 0;
    for (int n = 0; n < eval.N; ++n)
      if (eval.labels.object[n] == e.object && eval.labels.action[n] == e.action) seq = n;
    eval.experiment_sequence.push_back(seq);
    eval.goal_images.insert(eval.goal_images.end(), eval.frame(seq, T - 1), eval.frame(seq, T - 1) + eval.frame_size());
  }
  for (auto& x : c.expected) eval.expected.push_back({x.experiment, x.tool, x.object, x.action, x.effect});
  return eval;
}

}  // namespace

void write_synthetic_run(const std::string& dir, const SyntheticRunOptions& o) {
  std::filesystem::create_directories(dir);
  std::mt19937_64 rng(o.seed);
  const world::WorldConfig& c = world::default_config();
  Dataset train, eval;
  if (o.world) {
    train = make_set(c.training_tasks(), o.T, rng), eval = make_evaluation_set(c, o.T, rng);
    write_dataset(dir + "/world.h5", train), write_dataset(dir + "/eval.h5", eval);
  } else {  // the model outputs of the datasets already there (e.g. simulated from a user's config)
    train = read_dataset(dir + "/world.h5"), eval = read_dataset(dir + "/eval.h5");
  }
  const int T = train.T;

  // Cs(0): a centre per (action, tool) plus noise.
  std::normal_distribution<double> noise(0.0, 0.08);
  auto centre = [&](const std::string& tool, const std::string& action, int k) {
    const double a = (action.find("pull") == 0 ? 1.0 : -1.0), h = (action.find("high") != std::string::npos ? 1.0 : -1.0),
                 t = (tool == "rake" || tool == "unknown rake" ? 1.0 : -1.0);
    const double v[6] = {0.6 * a, 0.5 * h, 0.4 * t, 0.2 * a * h, 0.15 * t * h, 0.1 * a * t};
    return v[k % 6];
  };
  if (o.model) {
    mtrnn::MatR<double> cs0(train.N, o.cs);
    for (int n = 0; n < train.N; ++n)
      for (int k = 0; k < o.cs; ++k) cs0(n, k) = centre(train.labels.tool[n], train.labels.action[n], k) + noise(rng);
    mtrnn::write_trained_points(dir + "/model.h5", cs0, train.labels);  // Cs(0) and labels: what the figures read
  }
  const int E = int(eval.experiment_name.size());
  std::vector<float> gj(size_t(E) * T * 6);
  for (int e = 0; e < E; ++e)
    for (int t = 0; t < T; ++t)
      for (int j = 0; j < 6; ++j)
        gj[(size_t(e) * T + t) * 6 + j] = eval.joint(eval.experiment_sequence[e], t)[j] + float(0.05 * std::sin(0.1 * t));
  // recognized.h5 and generated.h5 through their writers: 3 features, 6 joints, one restart.
  const int F = 3, IO = F + 6;
  mtrnn::Generated gen;
  gen.B = E, gen.T = T, gen.F = F, gen.D = 6, gen.H = 48, gen.W = 64;
  gen.names = eval.experiment_name;
  gen.cs0.resize(E, o.cs);
  gen.io0 = mtrnn::MatR<double>::Zero(E, IO);
  gen.io.assign(size_t(E) * T * IO, 0.0);
  gen.features.assign(size_t(E) * T * F, 0.f);
  gen.joints = gj;
  {
    const char* as[] = {"pull low", "pull low", "pull low", "pull high"};
    const char* ts[] = {"rake", "rake", "stick", "rake"};
    for (int e = 0; e < E; ++e)
      for (int k = 0; k < o.cs; ++k) gen.cs0(e, k) = centre(ts[e % 4], as[e % 4], k) + noise(rng);
  }
  if (o.recognized) {
    mtrnn::RecognitionResult r;
    r.cs0 = gen.cs0;
    r.loss = mtrnn::Vec<double>::Zero(E);
    r.prior = mtrnn::Vec<double>::Zero(E);
    r.restart_loss = mtrnn::MatR<double>::Zero(E, 1);
    r.restart_cs0 = gen.cs0;
    r.best_restart.assign(E, 0);
    mtrnn::RecognitionRun run;
    run.model = dir + "/model.h5";
    run.eval = dir + "/eval_features.h5";
    mtrnn::write_recognized(dir + "/recognized.h5", eval.experiment_name, eval.experiment_sequence, r, gen,
                            gen.io0.cast<float>(), run);
  }
  if (o.generated) {
    for (int e = 0; e < E; ++e) {
      const uint8_t* p = eval.frame(eval.experiment_sequence[e], 0);
      gen.frames.insert(gen.frames.end(), p, p + eval.frame_size() * T);
    }
    for (size_t i = 0; i < gen.frames.size(); i += 7) gen.frames[i] = uint8_t(std::min(255, gen.frames[i] + 25));  // not a copy
    mtrnn::write_generated(dir + "/generated.h5", gen, dir + "/model.h5", dir + "/cae.h5");
  }
}

}  // namespace cslens::figures
