#include "world/play.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "core/thread_team.hpp"
#include "render/renderer.hpp"
#include "world/robot.hpp"
#include "world/simulate.hpp"

namespace cslens::world {

namespace {

// HSV (h in degrees, s and v in [0, 1]) to RGB in [0, 1].
Eigen::Vector3f hsv_to_rgb(double h, double s, double v) {
  const double c = v * s, hp = std::fmod(h, 360.0) / 60.0, x = c * (1 - std::fabs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1) r = c, g = x;
  else if (hp < 2) r = x, g = c;
  else if (hp < 3) g = c, b = x;
  else if (hp < 4) g = x, b = c;
  else if (hp < 5) r = x, b = c;
  else r = c, b = x;
  const double m = v - c;
  return Eigen::Vector3f(float(r + m), float(g + m), float(b + m));
}

struct Episode {
  ToolSpec tool;
  ObjectSpec object;
  ActionSpec action;
  Eigen::Vector2d offset;
};

Episode draw(const WorldConfig& c, uint64_t seed, long e) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + uint64_t(e));
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto colour = [&] { return hsv_to_rgb(U(0, 360), U(0.55, 0.95), U(0.55, 0.95)); };
  Episode ep;
  ToolSpec& t = ep.tool;
  t.has_head = U(0, 1) < 0.5;
  t.name = t.has_head ? "play rake" : "play stick";
  t.handle_length = U(0.26, 0.37);
  t.handle_half_width = U(0.006, 0.011);
  if (t.has_head) {
    t.head_half_width = U(0.04, 0.09);
    t.head_half_height = U(0.02, 0.04);
    t.head_drop = U(0.02, 0.04);
  }
  t.rgb = colour();
  ObjectSpec& o = ep.object;
  const double kind = U(0, 3);
  if (kind < 1) {
    o.shape = ObjectShape::Box;
    o.name = "play box";
    o.half_extents = {U(0.035, 0.065) / 2, U(0.035, 0.065) / 2, U(0.03, 0.12) / 2};
  } else if (kind < 2) {
    o.shape = ObjectShape::Cylinder;
    o.name = "play cylinder";
    const double r = U(0.018, 0.032);
    o.half_extents = {r, r, U(0.03, 0.12) / 2};
  } else {
    o.shape = ObjectShape::Sphere;
    o.name = "play ball";
    const double r = U(0.018, 0.032);
    o.half_extents = {r, r, r};
  }
  o.rgb = colour();
  ep.action = c.actions.at(size_t(U(0, double(c.actions.size()))) % c.actions.size());
  ep.offset = {U(-0.03, 0.03), U(-0.03, 0.03)};
  return ep;
}

std::string describe(const Episode& ep) {
  char s[200];
  const auto& h = ep.object.half_extents;
  std::snprintf(s, sizeof s, "%s %.2f m / %s %.0fx%.0fx%.0f mm / %s", ep.tool.name.c_str(), ep.tool.handle_length,
                ep.object.name.c_str(), 2000 * h.x(), 2000 * h.y(), 2000 * h.z(), ep.action.name.c_str());
  return s;
}

}  // namespace

Dataset simulate_play(const WorldConfig& c, const PlaySpec& spec, int threads, int first, int count) {
  if (spec.episodes < 0) throw std::invalid_argument("play: episodes must be >= 0, got " + std::to_string(spec.episodes));
  if (spec.frame_stride < 1 || spec.frame_stride > c.steps)
    throw std::invalid_argument("play: frame stride must be in [1, " + std::to_string(c.steps) + "], got " +
                                std::to_string(spec.frame_stride));
  if (c.actions.empty()) throw std::invalid_argument("play: the config has no actions");
  const int N = spec.episodes;  // redraws follow the whole set's numbering
  if (count < 0) first = 0, count = N;
  if (first < 0 || long(first) + count > N)
    throw std::invalid_argument("play: episodes " + std::to_string(first) + " to " + std::to_string(long(first) + count) +
                                " are outside the " + std::to_string(N));
  const int K = count;
  std::vector<Recording> recs(static_cast<size_t>(K));
  std::vector<std::string> names(static_cast<size_t>(K));
  for_each_index(K, threads, [&] {
    return [&, robot = Robot::nextage(), cam = render::Renderer(c.camera.width, c.camera.height, c.camera.supersample)](
               long i) mutable {
      // Draw again (episode i + N, i + 2N, ...) while the motion cannot be planned or recorded.
      std::string error;
      for (int attempt = 0; attempt < 20; ++attempt) {
        const Episode ep = draw(c, spec.seed, first + i + long(attempt) * N);
        WorldConfig w = c;
        w.object_jitter = 0;
        w.object_position += ep.offset;  // the motion is planned for the moved object
        w.tools = {ep.tool};
        w.objects = {ep.object};
        w.actions = {ep.action};
        w.excluded.clear();
        try {
          recs[size_t(i)] = record_task(w, robot, cam, {ep.tool.name, ep.object.name, ep.action.name});
          names[size_t(i)] = "play " + std::to_string(first + i) + ": " + describe(ep);
          return;
        } catch (const std::exception& e) {
          error = e.what();
        }
      }
      throw std::runtime_error("play episode " + std::to_string(first + i) + ": no plannable draw in 20 tries: " + error);
    };
  });

  // Keep every stride-th frame of each recording.
  const int S = spec.frame_stride, T = (c.steps + S - 1) / S;
  Dataset d = empty_dataset(c, "play");
  d.T = T;
  d.dt = c.dt * S;
  const size_t F = d.frame_size();
  for (int i = 0; i < K; ++i) {
    const Recording& r = recs[size_t(i)];
    Recording k;
    k.task = r.task;
    k.effect = r.effect;
    k.images.assign(size_t(T) * F, 0);
    k.joints.assign(size_t(T) * 6, 0);
    k.pose.assign(size_t(T) * 7, 0);
    for (int t = 0; t < T; ++t) {
      const size_t src = size_t(t) * S;
      std::copy_n(r.images.data() + src * F, F, k.images.data() + size_t(t) * F);
      std::copy_n(r.joints.data() + src * 6, 6, k.joints.data() + size_t(t) * 6);
      std::copy_n(r.pose.data() + src * 7, 7, k.pose.data() + size_t(t) * 7);
    }
    append_recording(d, k, names[size_t(i)]);
  }
  return d;
}

}  // namespace cslens::world
