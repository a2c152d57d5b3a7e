#include "verdict/evidence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/placement.hpp"
#include "nn/quality.hpp"
#include "verdict/rule.hpp"
#include "world/effects.hpp"
#include "world/scene.hpp"
#include "world/simulate.hpp"

namespace cslens::verdict {

namespace {

nn::Rgb rgb8(const Eigen::Vector3f& c) {
  auto q = [](float v) { return uint8_t(std::lround(255 * std::clamp(v, 0.0f, 1.0f))); };
  return {q(c.x()), q(c.y()), q(c.z())};
}

// The world point on the horizontal plane z whose projection is pixel (u, v): Newton's method on
// the camera model from `guess`, with a forward-difference Jacobian (1 mm).
Eigen::Vector2d table_point(const render::Camera& cam, int W, int H, const Eigen::Vector2d& uv, double z,
                            Eigen::Vector2d p) {
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d f = cam.project({p.x(), p.y(), z}, W, H) - uv;
    Eigen::Matrix2d J;
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d q = p;
      q[k] += 1e-3;
      J.col(k) = (cam.project({q.x(), q.y(), z}, W, H) - uv - f) / 1e-3;
    }
    const Eigen::Vector2d step = J.fullPivLu().solve(f);
    p -= step;
    if (step.norm() < 1e-6) break;
  }
  return p;
}

}  // namespace

const std::vector<std::string>& LatentSpace::column(const std::string& factor) const {
  if (factor == "object_class") return object_class;
  return labels.column(factor);
}

LatentSpace make_latent_space(const analysis::Points& trained, const Labels& labels, const world::WorldConfig& c) {
  if (trained.rows() != long(labels.name.size()))
    throw std::invalid_argument("latent space: " + std::to_string(trained.rows()) + " trained Cs(0) but " +
                                std::to_string(labels.name.size()) + " labels");
  LatentSpace s;
  s.trained = trained;
  s.labels = labels;
  for (const auto& o : labels.object) s.object_class.push_back(object_class(c, o));
  std::vector<double> nn;
  for (long i = 0; i < trained.rows(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (long j = 0; j < trained.rows(); ++j)
      if (j != i) best = std::min(best, (trained.row(i) - trained.row(j)).norm());
    if (std::isfinite(best)) nn.push_back(best);
  }
  s.spacing = nn.empty() ? 1.0 : nn::median(nn);
  if (!(s.spacing > 0)) s.spacing = 1.0;
  return s;
}

std::vector<Evidence> latent_evidence(const LatentSpace& s, const analysis::Points& q) {
  const long N = s.trained.rows();
  std::vector<analysis::NamedLabeling> factors;
  for (const auto& f : kFactors) factors.push_back({f, analysis::encode_labels(s.column(f))});
  analysis::PlaceOptions opt;
  opt.k_nearest = int(std::min<long>(3, N));
  opt.harmonic.k = int(std::min<long>(5, N + q.rows() - 1));
  const analysis::PlacementResult pr = analysis::place(s.trained, q, factors[0].second, factors, opt);
  std::vector<Evidence> out;
  for (long m = 0; m < q.rows(); ++m) {
    Evidence e;
    e.kind = "latent";
    const Eigen::VectorXd d = (s.trained.rowwise() - q.row(m)).rowwise().norm();  // (N)
    Eigen::Index k1 = 0;
    const double d1 = d.minCoeff(&k1);
    nlohmann::json nearest = nlohmann::json::array();
    for (size_t i = 0; i < pr.points[m].nearest.size(); ++i)
      nearest.push_back({{"name", s.labels.name[pr.points[m].nearest[i]]}, {"distance", pr.points[m].nearest_dist[i]}});
    e.detail = {{"nearest", nearest}, {"distance", d1}, {"distance_relative", d1 / s.spacing},
                {"trained_spacing", s.spacing}};
    for (size_t f = 0; f < kFactors.size(); ++f) {
      const auto& col = s.column(kFactors[f]);
      const std::string label = col[k1];
      double d_other = std::numeric_limits<double>::infinity();
      for (long n = 0; n < N; ++n)
        if (col[n] != label) d_other = std::min(d_other, d[n]);
      const analysis::FactorDistribution& lp = pr.points[m].factors[f];
      double p_label = 0;
      for (size_t k = 0; k < lp.labels.size(); ++k)
        if (lp.labels[k] == label) p_label = lp.p[k];
      Reading r;
      r.label = label;
      const bool margin = d_other >= kLatentMargin * d1;
      const bool lp_agrees = lp.reached && lp.most_likely == label;
      r.decided = margin && lp_agrees;
      char buf[200];
      std::snprintf(buf, sizeof buf, "nearest %s at %.3f, nearest other label at %.3f (x%.2f); propagation p = %.2f%s",
                    label.c_str(), d1, d_other, d1 > 0 ? d_other / d1 : INFINITY, p_label,
                    lp.reached ? (lp_agrees ? "" : (", most likely " + lp.most_likely).c_str()) : ", not reached");
      r.why = buf;
      e.factors[kFactors[f]] = r;
      nlohmann::json dist = nlohmann::json::object();
      for (size_t k = 0; k < lp.labels.size(); ++k) dist[lp.labels[k]] = lp.p[k];
      e.detail["propagation"][kFactors[f]] = dist;
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::string effect_from_displacement(double dx, double dy, bool sphere) {
  if (std::hypot(dx, dy) < world::kMovedThreshold) return "does not move";
  if (sphere) return "rolls";
  return -dx >= std::abs(dy) ? "slides toward" : "slides sideways";
}

namespace {

// Every colour the world draws: table, the robot's grey, every tool, every object (training and
// evaluation), with what each entry stands for ("" where it is not a tool or not an object).
struct WorldColours {
  std::vector<nn::Rgb> palette;
  std::vector<std::string> tool_of, object_of;  // entry -> tool, object name
  std::vector<std::string> trained_of, class_of;  // entry -> trained tool it resembles, object class
};

WorldColours world_colours(const world::WorldConfig& c) {
  WorldColours w;
  w.palette = {rgb8(c.table_rgb), {128, 128, 128}};
  w.tool_of = {"", ""};
  w.object_of = {"", ""};
  std::vector<const world::ToolSpec*> tools;
  for (const auto& t : c.tools) tools.push_back(&t);
  if (!c.eval_tool.name.empty()) tools.push_back(&c.eval_tool);
  for (const auto* t : tools) w.palette.push_back(rgb8(t->rgb)), w.tool_of.push_back(t->name), w.object_of.push_back("");
  std::vector<const world::ObjectSpec*> objects;
  for (const auto& o : c.objects) objects.push_back(&o);
  for (const auto& o : c.eval_objects) objects.push_back(&o);
  for (const auto* o : objects) w.palette.push_back(rgb8(o->rgb)), w.tool_of.push_back(""), w.object_of.push_back(o->name);
  for (size_t k = 0; k < w.palette.size(); ++k) {
    w.trained_of.push_back(w.tool_of[k].empty() ? "" : trained_tool_like(c, w.tool_of[k]));
    w.class_of.push_back(w.object_of[k].empty() ? "" : object_class(c, w.object_of[k]));
  }
  return w;
}

using Centroids = std::vector<std::vector<nn::Centroid>>;  // (T, palette entries)

// Tool: the trained tool whose colours cover the most pixels over the predicted frames, seen in at
// least a tenth of them and kToolPixelRatio times the next.
void read_tool(const world::WorldConfig& c, const WorldColours& w, const Centroids& cen, Evidence& e) {
  const int T = int(cen.size());
  std::map<std::string, long> pixels, seen;
  for (const auto& t : c.training_tools) pixels[t] = 0, seen[t] = 0;
  for (int t = 1; t < T; ++t)
    for (size_t k = 0; k < w.palette.size(); ++k) {
      if (w.trained_of[k].empty()) continue;
      pixels[w.trained_of[k]] += cen[t][k].pixels;
      if (cen[t][k].pixels >= kMinPixels) seen[w.trained_of[k]]++;
    }
  std::vector<std::pair<long, std::string>> order;
  for (auto& [t, n] : pixels) order.push_back({n, t});
  std::sort(order.rbegin(), order.rend());
  Reading r;
  r.label = order.empty() || order[0].first == 0 ? "" : order[0].second;
  const long second = order.size() > 1 ? order[1].first : 0;
  r.decided = !r.label.empty() && seen[r.label] * 10 >= (T - 1) && order[0].first >= kToolPixelRatio * second;
  std::string counts;
  for (auto& [t, n] : pixels) counts += (counts.empty() ? "" : ", ") + t + " " + std::to_string(n) + " px in " +
                                        std::to_string(seen[t]) + " frames";
  r.why = counts;
  e.factors["tool"] = r;
  e.detail["tool_pixels"] = pixels;
  e.detail["tool_frames"] = seen;
}

// The effect on object `ident` of class `cls`: the centroid of that class's pixels in the last
// frame that shows at least kMinPixels of them (a pulled object may end hidden under the rake's
// head), against the given state (frame 0), on the table.
void read_effect(const world::WorldConfig& c, const WorldColours& w, const Centroids& cen, const std::string& cls,
                 const std::string& ident, int H, int W, Evidence& e) {
  const int T = int(cen.size());
  const auto union_at = [&](int t) {  // centroid of the class's pixels in frame t
    nn::Centroid u;
    for (size_t k = 0; k < w.palette.size(); ++k) {
      if (w.class_of[k] != cls || cen[t][k].pixels == 0) continue;
      u.x = (u.x * u.pixels + cen[t][k].x * cen[t][k].pixels) / double(u.pixels + cen[t][k].pixels);
      u.y = (u.y * u.pixels + cen[t][k].y * cen[t][k].pixels) / double(u.pixels + cen[t][k].pixels);
      u.pixels += cen[t][k].pixels;
    }
    return u;
  };
  const world::ObjectSpec& obj = c.object(ident);
  const render::Camera cam = world::head_camera(c);
  const Eigen::Vector3d home = world::object_start(c, obj);
  const nn::Centroid start = union_at(0);
  const Eigen::Vector2d a = start.pixels >= kMinPixels
                                ? table_point(cam, W, H, {start.x + 0.5, start.y + 0.5}, home.z(), home.head<2>())
                                : Eigen::Vector2d(home.head<2>());
  int t1 = -1;
  nn::Centroid end;
  for (int t = T - 1; t >= 1 && t1 < 0; --t)
    if ((end = union_at(t)).pixels >= kMinPixels) t1 = t;
  const Eigen::Vector2d b = table_point(cam, W, H, {end.x + 0.5, end.y + 0.5}, home.z(), home.head<2>());
  const Eigen::Vector2d dxy = b - a;
  // The image cannot resolve less than kPixelFloor pixels of travel: below the larger of that
  // (on the table at the object's start) and the world's 1 cm, the object did not move.
  const Eigen::Vector2d uv0 = cam.project(home, W, H);
  const double floor_m =
      (table_point(cam, W, H, uv0 + Eigen::Vector2d(kPixelFloor, 0), home.z(), home.head<2>()) -
       table_point(cam, W, H, uv0, home.z(), home.head<2>())).norm();
  const bool still = dxy.norm() < std::max(world::kMovedThreshold, floor_m);
  Reading eff;
  eff.label = still ? "does not move" : effect_from_displacement(dxy.x(), dxy.y(), obj.shape == world::ObjectShape::Sphere);
  eff.decided = true;
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "the %s moved %.1f cm toward, %.1f cm sideways from the given state to frame %d (still below %.1f cm)",
                cls.c_str(), -dxy.x() * 100, dxy.y() * 100, t1, 100 * std::max(world::kMovedThreshold, floor_m));
  eff.why = buf;
  e.factors["effect"] = eff;
  e.detail["object"] = ident;
  e.detail["object_dx_m"] = dxy.x();
  e.detail["object_dy_m"] = dxy.y();
  e.detail["object_last_frame"] = t1;
}

}  // namespace

Evidence image_evidence(const world::WorldConfig& c, const uint8_t* frames, int T, int H, int W) {
  Evidence e;
  e.kind = "images";
  const WorldColours w = world_colours(c);
  const size_t fs = size_t(H) * W * 3;
  Centroids cen(T);  // every entry's pixels, one pass per frame
  for (int t = 0; t < T; ++t) cen[t] = nn::palette_centroids(frames + t * fs, H, W, w.palette);
  read_tool(c, w, cen, e);
  // Object: decoded objects are small and their colours drift between the world's object colours,
  // so the class is read from all object colours together: the class (short / tall) whose colours
  // cover the most pixels over the predicted frames, at least twice the other's.
  std::map<std::string, long> class_pixels, object_pixels;
  for (int t = 1; t < T; ++t)
    for (size_t k = 0; k < w.palette.size(); ++k) {
      if (w.object_of[k].empty()) continue;
      class_pixels[w.class_of[k]] += cen[t][k].pixels;
      object_pixels[w.object_of[k]] += cen[t][k].pixels;
    }
  Reading cls;
  std::vector<std::pair<long, std::string>> order;
  for (auto& [k, n] : class_pixels) order.push_back({n, k});
  std::sort(order.rbegin(), order.rend());
  const long second = order.size() > 1 ? order[1].first : 0;
  std::string counts;
  for (auto& [n, k] : order) counts += (counts.empty() ? "" : ", ") + k + " colours " + std::to_string(n) + " px";
  e.detail["object_class_pixels"] = class_pixels;
  if (order.empty() || order[0].first < kMinPixels || order[0].first < kToolPixelRatio * second) {
    Reading eff;
    cls.why = eff.why = "no object class dominates the predicted frames (" + counts + ")";
    e.factors["object_class"] = cls;
    e.factors["effect"] = eff;
    return e;
  }
  cls.label = order[0].second;
  cls.decided = true;
  std::string ident;  // the object of that class seen most, for its height and shape
  long most = -1;
  for (auto& [name, n] : object_pixels)
    if (object_class(c, name) == cls.label && n > most) most = n, ident = name;
  cls.why = counts + " (most: " + ident + ")";
  e.factors["object_class"] = cls;
  read_effect(c, w, cen, cls.label, ident, H, W, e);
  return e;
}

double stroke_band(const world::WorldConfig& c) {
  double gap = std::numeric_limits<double>::infinity();
  for (const auto& a : c.actions)
    for (const auto& b : c.actions)
      if (std::abs(a.hand_height - b.hand_height) > 1e-9) gap = std::min(gap, std::abs(a.hand_height - b.hand_height));
  return std::isfinite(gap) ? gap / 2 : kStrokeBand;
}

Evidence motion_evidence(const world::WorldConfig& c, const world::Robot& robot, const float* joints, int T) {
  Evidence e;
  e.kind = "motion";
  std::vector<Eigen::Vector3d> p(T);
  for (int t = 0; t < T; ++t) {
    world::Joints q;
    for (int j = 0; j < 6; ++j) q[j] = joints[t * 6 + j];
    p[t] = robot.grip_pose(q).translation();
  }
  double zmin = std::numeric_limits<double>::infinity();
  for (auto& x : p) zmin = std::min(zmin, x.z());
  const double band = stroke_band(c);
  // Of the runs of steps within the band above the lowest height, the one travelling farthest.
  int best0 = 0, best1 = 0;
  double travel = -1;
  for (int t = 0; t < T;) {
    if (p[t].z() > zmin + band) { ++t; continue; }
    int u = t;
    while (u + 1 < T && p[u + 1].z() <= zmin + band) ++u;
    const double run = (p[u] - p[t]).head<2>().norm();
    if (run > travel) travel = run, best0 = t, best1 = u;
    t = u + 1;
  }
  const Eigen::Vector3d d = p[best1] - p[best0];
  std::vector<double> zs;
  for (int t = best0; t <= best1; ++t) zs.push_back(p[t].z() - c.table_height);
  const double height = nn::median(zs);
  Reading r;
  char buf[200];
  std::snprintf(buf, sizeof buf, "stroke over steps %d-%d: grip %.1f cm back, %.1f cm sideways at %.1f cm above the table",
                best0, best1, -d.x() * 100, d.y() * 100, height * 100);
  r.why = buf;
  e.detail = {{"stroke_begin", best0}, {"stroke_end", best1}, {"dx_m", d.x()}, {"dy_m", d.y()}, {"height_m", height}};
  std::optional<world::ActionKind> kind;
  if (d.head<2>().norm() < kMinStroke) r.why += ": no stroke";
  else if (-d.x() >= std::abs(d.y())) kind = world::ActionKind::Pull;
  else if (std::abs(d.y()) > std::abs(d.x())) kind = world::ActionKind::Push;
  else r.why += ": the grip moves forward, neither a pull nor a push";
  if (kind) {
    double best = std::numeric_limits<double>::infinity();
    for (const auto& a : c.actions)
      if (a.kind == *kind && std::abs(a.hand_height - height) < best) best = std::abs(a.hand_height - height), r.label = a.name;
    r.decided = !r.label.empty();
  }
  e.factors["action"] = r;
  return e;
}

Evidence execution_evidence(const std::optional<std::string>& effect, const std::string& missing,
                            const std::string& in_hand, const std::string& detected_tool) {
  Evidence e;
  e.kind = "execution";
  Reading r;
  if (!effect) {
    e.available = false;
    e.missing = missing;
    r.why = missing;
  } else if (detected_tool != in_hand) {
    r.label = *effect;
    r.why = "not testable: the detection is the " + (detected_tool.empty() ? std::string("undecided tool") : detected_tool) +
            ", the hand holds a " + in_hand;
    e.detail["testable"] = false;
  } else {
    r.label = *effect;
    r.decided = true;
    r.why = "played with the tool in the hand: " + *effect;
    e.detail["testable"] = true;
  }
  e.factors["effect"] = r;
  return e;
}

}  // namespace cslens::verdict
