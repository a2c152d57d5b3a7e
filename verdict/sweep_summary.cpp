#include "verdict/sweep_summary.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "render/plot.hpp"
#include "verdict/verdict.hpp"

namespace cslens::verdict {

Interval wilson(int k, int n, double z) {
  if (n <= 0) return {0, 1};
  const double p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

namespace {

nlohmann::json stats(const std::vector<double>& v) {
  if (v.empty()) return nullptr;
  double mean = 0, lo = v[0], hi = v[0];
  for (double x : v) mean += x, lo = std::min(lo, x), hi = std::max(hi, x);
  mean /= v.size();
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(var / (v.size() - 1)) : 0.0;
  return {{"mean", mean}, {"sd", sd}, {"min", lo}, {"max", hi}, {"n", v.size()}};
}

}  // namespace

namespace {

// Everything summarise counts over the seeds' verdicts and reports.
struct SweepTally {
  struct Seq {
    std::string set;
    int n = 0, satisfied = 0, effect = 0, tool_action = 0;
    std::vector<double> dist;
    std::vector<int> per_seed;
  };
  std::map<std::string, Seq> by_seq;
  std::vector<std::string> order;  // sequence names in first-seen order
  std::map<std::string, std::map<std::string, std::map<std::string, int>>> confusion;  // factor -> truth -> detected
  std::map<std::string, std::vector<double>> latent, metrics;
  std::map<std::string, std::vector<double>> agreement;  // evidence kind -> per sequence-seed share
  std::map<std::string, int> spoke;                      // evidence kind -> sequence-seeds where it decided something
  // evidence kind -> factor -> [sequences, decided, correct] on the grid and validation (truth known)
  std::map<std::string, std::map<std::string, std::array<int, 3>>> accuracy;

  void add_sequence(const nlohmann::json& q);
  void add_seed(const SeedResult& s);
  void write(nlohmann::json& out);
};

void SweepTally::add_sequence(const nlohmann::json& q) {
  const std::string name = q.at("name");
  if (!by_seq.count(name)) order.push_back(name);
  Seq& t = by_seq[name];
  t.set = q.at("set");
  t.n++;
  const bool ok = q.at("satisfied").get<bool>();
  t.satisfied += ok;
  t.per_seed.push_back(ok);
  t.effect += q.at("effect_reproduced").get<bool>();
  t.dist.push_back(q.at("distance_relative").get<double>());
  for (const auto& [kind, a] : q.at("agreement").items()) {
    spoke[kind] += 0;
    if (a.is_number()) agreement[kind].push_back(a), spoke[kind]++;
  }
  const auto& d = q.at("detected");
  auto label = [&](const char* f) { return d.at(f).at("label").is_null() ? d.at(f).at("status").get<std::string>() : d.at(f).at("label").get<std::string>(); };
  t.tool_action += label("tool") == q.at("tool_in_hand").get<std::string>() && label("action") == q.at("performed_action").get<std::string>();
  if (t.set == "experiment") return;
  const std::map<std::string, std::string> truth = {{"tool", q.at("tool_in_hand")}, {"action", q.at("performed_action")},
                                                    {"object_class", q.at("object_class")}, {"effect", q.at("observed_effect")}};
  for (const auto& [kind, ev] : q.at("evidence").items())
    for (const auto& [f, r] : ev.at("factors").items()) {
      auto& a = accuracy[t.set + "/" + kind][f];
      a[0]++;
      if (!r.at("decided").get<bool>()) continue;
      a[1]++;
      a[2] += r.at("label").get<std::string>() == truth.at(f);
    }
}

void SweepTally::add_seed(const SeedResult& s) {
  for (const auto& q : s.verdict.at("sequences")) add_sequence(q);
  const nlohmann::json grid = s.verdict.value("grid_confusion", nlohmann::json::object());
  for (const auto& [f, rows] : grid.items())
    for (const auto& [truth, row] : rows.items())
      for (const auto& [det, n] : row.items()) confusion[f][truth][det] += n.get<int>();
  const auto& l = s.verdict.at("latent");
  latent["pull_purity"].push_back(l.at("pull_purity"));
  latent["pull_height_loo"].push_back(l.at("pull_height_loo"));
  for (const auto& [f, j] : l.at("separation").items()) latent["loo_accuracy/" + f].push_back(j.at("loo_accuracy"));
  if (!s.report.is_object() || !s.report.contains("factors")) return;
  for (const auto& f : s.report["factors"]) {
    const std::string name = f.at("factor");
    for (const char* k : {"silhouette", "loo_accuracy", "majority"})
      if (f.contains(k) && f[k].is_number()) metrics[name + "/" + k].push_back(f[k]);
    for (const char* group : {"purity", "ari"})
      if (f.contains(group))
        for (const auto& [m, v] : f[group].items())
          if (v.is_number()) metrics[name + "/" + group + "_" + m].push_back(v);
  }
}

void SweepTally::write(nlohmann::json& out) {
  nlohmann::json seqs = nlohmann::json::array();
  int exp_n = 0, exp_ok = 0, grid_n = 0, grid_ta = 0, grid_ok = 0, val_n = 0, val_ok = 0, val_ta = 0;
  for (const auto& name : order) {
    const Seq& t = by_seq[name];
    const Interval w = wilson(t.satisfied, t.n);
    seqs.push_back({{"name", name}, {"set", t.set}, {"seeds", t.n}, {"satisfied", t.satisfied},
                    {"wilson95", {w.lo, w.hi}}, {"effect_reproduced", t.effect}, {"tool_action_correct", t.tool_action},
                    {"per_seed", t.per_seed}, {"distance_relative", stats(t.dist)}});
    if (t.set == "experiment") exp_n += t.n, exp_ok += t.satisfied;
    else if (t.set == "grid") grid_n += t.n, grid_ta += t.tool_action, grid_ok += t.satisfied;
    else val_n += t.n, val_ok += t.satisfied, val_ta += t.tool_action;
  }
  out["sequences"] = seqs;
  const Interval we = wilson(exp_ok, exp_n), wg = wilson(grid_ta, grid_n);
  out["totals"] = {{"experiment_seeds", exp_n}, {"experiments_satisfied", exp_ok}, {"experiments_wilson95", {we.lo, we.hi}},
                   {"grid_sequence_seeds", grid_n}, {"grid_satisfied", grid_ok}, {"grid_tool_action_correct", grid_ta},
                   {"grid_tool_action_wilson95", {wg.lo, wg.hi}}, {"validation_sequence_seeds", val_n},
                   {"validation_satisfied", val_ok}, {"validation_tool_action_correct", val_ta}};
  out["confusion"] = confusion;
  nlohmann::json aj = nlohmann::json::object();
  for (const auto& [kind, n] : spoke) {
    const auto& v = agreement[kind];
    double mean = 0;
    for (double x : v) mean += x;
    aj[kind] = {{"decided_in", n}, {"mean_agreement", v.empty() ? nlohmann::json() : nlohmann::json(mean / v.size())}};
  }
  out["evidence_agreement"] = aj;
  nlohmann::json acc = nlohmann::json::object();
  for (const auto& [kind, fs] : accuracy)
    for (const auto& [f, a] : fs) acc[kind][f] = {{"sequences", a[0]}, {"decided", a[1]}, {"correct", a[2]}};
  out["evidence_accuracy"] = acc;
  nlohmann::json lj = nlohmann::json::object(), mj = nlohmann::json::object();
  for (const auto& [k, v] : latent) lj[k] = stats(v);
  for (const auto& [k, v] : metrics) mj[k] = stats(v);
  out["latent"] = lj;
  out["latent_per_seed"] = {{"pull_purity", latent["pull_purity"]}, {"pull_height_loo", latent["pull_height_loo"]}};
  out["report_metrics"] = mj;
}

}  // namespace

nlohmann::json summarise(const std::vector<SeedResult>& seeds) {
  nlohmann::json out = {{"format", "cslens-sweep"}, {"format_version", 1}, {"seeds", nlohmann::json::array()},
                        {"seed_numbers", nlohmann::json::array()}};
  SweepTally tally;
  for (const auto& s : seeds) {
    out["seeds"].push_back(s.seed);
    out["seed_numbers"].push_back(s.number);
    tally.add_seed(s);
  }
  tally.write(out);
  return out;
}

std::string summary_markdown(const nlohmann::json& s) {
  std::ostringstream o;
  char buf[512];
  const int K = int(s["seeds"].size());
  o << "# Sweep over " << K << " seeds\n\n";
  const auto& t = s["totals"];
  std::snprintf(buf, sizeof buf,
                "Experiments: the condition of Table II satisfied in **%d of %d** experiment-seeds (Wilson 95 %% %.2f to "
                "%.2f). Detection grid: (tool, action) correct in **%d of %d** sequence-seeds (%.2f to %.2f); the "
                "whole condition in %d.\n\n",
                t["experiments_satisfied"].get<int>(), t["experiment_seeds"].get<int>(), t["experiments_wilson95"][0].get<double>(),
                t["experiments_wilson95"][1].get<double>(), t["grid_tool_action_correct"].get<int>(),
                t["grid_sequence_seeds"].get<int>(), t["grid_tool_action_wilson95"][0].get<double>(),
                t["grid_tool_action_wilson95"][1].get<double>(), t["grid_satisfied"].get<int>());
  o << buf;
  if (t["validation_sequence_seeds"].get<int>() > 0) {
    std::snprintf(buf, sizeof buf,
                  "Validation (training tasks recognised without their own Cs(0), the data on which settings may be "
                  "chosen): condition satisfied in %d of %d task-seeds, (tool, action) correct in %d.\n\n",
                  t["validation_satisfied"].get<int>(), t["validation_sequence_seeds"].get<int>(),
                  t["validation_tool_action_correct"].get<int>());
    o << buf;
  }
  o << "| sequence | set | satisfied | Wilson 95 % | effect reproduced | (tool, action) correct | distance / spacing (mean, min-max) |\n"
       "|---|---|---|---|---|---|---|\n";
  for (const auto& q : s["sequences"]) {
    if (q["set"] == "validation") continue;  // 36 rows: in sweep.json
    const auto& d = q["distance_relative"];
    std::snprintf(buf, sizeof buf, "| %s | %s | %d / %d | %.2f-%.2f | %d | %d | %.2f (%.2f-%.2f) |\n",
                  q["name"].get<std::string>().c_str(), q["set"].get<std::string>().c_str(), q["satisfied"].get<int>(),
                  q["seeds"].get<int>(), q["wilson95"][0].get<double>(), q["wilson95"][1].get<double>(),
                  q["effect_reproduced"].get<int>(), q["tool_action_correct"].get<int>(), d["mean"].get<double>(),
                  d["min"].get<double>(), d["max"].get<double>());
    o << buf;
  }
  o << "\n## Evidence kinds: how often each decided something, and its agreement with the combined detection\n\n"
       "| evidence | sequence-seeds with a decided reading | mean share of its readings equal to the detection |\n|---|---|---|\n";
  for (const auto& [kind, a] : s["evidence_agreement"].items()) {
    std::snprintf(buf, sizeof buf, "| %s | %d | %s |\n", kind.c_str(), a["decided_in"].get<int>(),
                  a["mean_agreement"].is_null() ? "–" : std::to_string(a["mean_agreement"].get<double>()).substr(0, 4).c_str());
    o << buf;
  }
  o << "\n## Each evidence kind against the truth (grid and validation: the task recorded is known)\n\n"
       "Cells: correct / decided / sequence-seeds.\n\n| set / evidence | tool | object class | action | effect |\n|---|---|---|---|---|\n";
  for (const auto& [kind, fs] : s["evidence_accuracy"].items()) {
    o << "| " << kind;
    for (const char* f : {"tool", "object_class", "action", "effect"}) {
      if (!fs.contains(f)) { o << " | "; continue; }
      const auto& a = fs[f];
      o << " | " << a["correct"].get<int>() << " / " << a["decided"].get<int>() << " / " << a["sequences"].get<int>();
    }
    o << " |\n";
  }
  if (!s["confusion"].empty()) {
    o << "\n## Detection grid: confusion per factor (rows: truth, columns: detected; over all seeds)\n";
    o << confusion_markdown(s["confusion"]);
  }
  auto stat_table = [&](const char* title, const nlohmann::json& m) {
    o << "\n## " << title << "\n\n| measure | mean | sd | min | max |\n|---|---|---|---|---|\n";
    for (const auto& [k, v] : m.items()) {
      if (v.is_null()) continue;
      std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f | %.3f | %.3f |\n", k.c_str(), v["mean"].get<double>(),
                    v["sd"].get<double>(), v["min"].get<double>(), v["max"].get<double>());
      o << buf;
    }
  };
  stat_table("Latent structure of the trained Cs(0) (verdict.json)", s["latent"]);
  stat_table("Cluster metrics per factor (report.json)", s["report_metrics"]);
  return o.str();
}

void summary_figure(const nlohmann::json& s, const std::string& png) {
  render::Figure fig;
  fig.width = 2000;
  fig.height = 1100;
  fig.font_scale = 0.6;
  fig.rows = 2;
  fig.title = "Sweep over " + std::to_string(s["seeds"].size()) + " seeds";
  fig.legend = render::LegendPlace::Bottom;
  render::Panel bars;
  bars.kind = render::PanelKind::Bars;
  bars.title = "Share of seeds satisfying the condition (Table II / generalised rule)";
  bars.ylabel = "share of seeds";
  bars.y = {0, 1.05};
  render::BarSegment sat{"satisfied", render::Rgb{0, 114, 178}, {}, ""};
  render::BarSegment lo{"Wilson 95 % lower bound", render::Rgb{230, 159, 0}, {}, ""};
  for (const auto& q : s["sequences"]) {
    if (q["set"] == "validation") continue;
    std::string n = q["name"];
    // "unknown rake/box X/pull low" -> "X/pull low": the grid's tool is always the unknown one
    const size_t slash = n.find('/');
    if (slash != std::string::npos) n = n.substr(slash + 1);
    if (n.rfind("box ", 0) == 0) n = n.substr(4);
    bars.bars.categories.push_back(n);
    sat.values.push_back(double(q["satisfied"].get<int>()) / std::max(1, q["seeds"].get<int>()));
    lo.values.push_back(q["wilson95"][0].get<double>());
  }
  bars.bars.segments = {sat, lo};
  fig.panels.push_back(bars);
  std::vector<double> xs;  // each seed at its number: a --seed-list 3,4,5 sweep at 3, 4 and 5
  for (const auto& n : s["seed_numbers"]) xs.push_back(n.get<double>());
  render::Panel xy;
  xy.title = "Pull tasks' Cs(0) per seed";
  xy.xlabel = "seed";
  xy.ylabel = "score";
  xy.y = {0, 1.05};
  const std::vector<std::pair<const char*, render::Rgb>> lines = {{"pull_purity", {0, 158, 115}},
                                                                   {"pull_height_loo", {204, 121, 167}}};
  for (const auto& [key, colour] : lines) {
    render::Series sr;
    sr.label = std::string(key) == "pull_purity" ? "k-means purity vs (tool, pull height)" : "pull height, leave-one-out accuracy";
    sr.colour = colour;
    sr.line = render::LineStyle::None;
    sr.marker = std::string(key) == "pull_purity" ? "■" : "●";
    sr.marker_scale = std::string(key) == "pull_purity" ? 1.4 : 1.0;
    const auto& v = s["latent_per_seed"][key];
    for (size_t i = 0; i < v.size(); ++i) sr.x.push_back(xs.at(i)), sr.y.push_back(v[i].get<double>());
    xy.series.push_back(sr);
  }
  const double first = xs.empty() ? 0 : *std::min_element(xs.begin(), xs.end());
  const double last = xs.empty() ? 0 : *std::max_element(xs.begin(), xs.end());
  xy.x = {first - 0.5, last + 0.5};
  fig.panels.push_back(xy);
  draw(fig, png);
}

}  // namespace cslens::verdict
