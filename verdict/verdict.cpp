#include "verdict/verdict.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/run_layout.hpp"
#include "analysis/factor_metrics.hpp"
#include "analysis/kmeans.hpp"
#include "analysis/label_metrics.hpp"
#include "figures/run_dir.hpp"
#include "mtrnn/checkpoint.hpp"
#include "mtrnn/results_io.hpp"
#include "nn/codec.hpp"

namespace cslens::verdict {

namespace {

Combined combine(const std::vector<const Evidence*>& kinds, const std::string& factor) {
  std::map<std::string, int> votes;
  Combined c;
  for (const Evidence* e : kinds) {
    auto it = e->factors.find(factor);
    if (it == e->factors.end() || !it->second.decided) continue;
    votes[it->second.label]++;
    c.voters++;
  }
  if (votes.empty()) {
    c.status = "undecided";
    return c;
  }
  int top = 0, ties = 0;
  for (auto& [l, n] : votes) top = std::max(top, n);
  for (auto& [l, n] : votes)
    if (n == top) ties++, c.label = l;
  c.votes = top;
  if (ties > 1) {
    c.label.clear();
    c.status = "split";
  } else {
    c.status = top == c.voters ? "agreed" : "majority";
  }
  return c;
}

std::string effect_class(const std::string& effect) {
  return effect.rfind("slides", 0) == 0 ? "slides" : effect;
}

}  // namespace

SequenceVerdict judge(const SequenceInput& in, Evidence latent, Evidence images, Evidence motion,
                      const std::optional<std::string>& executed, const std::string& executed_missing) {
  SequenceVerdict v;
  v.in = in;
  v.distance_relative = latent.detail.value("distance_relative", 0.0);
  const Combined tool = combine({&latent, &images}, "tool");
  Evidence exec = execution_evidence(executed, executed_missing, in.tool_in_hand, tool.label);
  v.evidence = {std::move(latent), std::move(images), std::move(motion), std::move(exec)};
  std::vector<const Evidence*> all;
  for (const auto& e : v.evidence) all.push_back(&e);
  for (const auto& f : kFactors) v.detected[f] = f == "tool" ? tool : combine(all, f);
  const Combination got{v.detected["tool"].label, v.detected["object_class"].label, v.detected["action"].label, 0};
  const bool complete = !got.tool.empty() && !got.object_class.empty() && !got.action.empty();
  v.satisfied = complete && std::find(in.acceptable.begin(), in.acceptable.end(), got) != in.acceptable.end();
  v.feasible_ok = complete && std::find(in.feasible.begin(), in.feasible.end(), got) != in.feasible.end();
  v.effect_reproduced = v.detected["effect"].label == in.observed_effect;
  for (const auto& e : v.evidence) {
    int n = 0, agree = 0;
    for (const auto& [f, r] : e.factors) {
      if (!r.decided || v.detected[f].label.empty()) continue;
      ++n;
      agree += r.label == v.detected[f].label;
    }
    v.agreement[e.kind] = n ? double(agree) / n : -1.0;
  }
  return v;
}

LatentStructure latent_structure(const LatentSpace& s, const world::WorldConfig& c) {
  LatentStructure out;
  std::vector<int> pulls;
  for (size_t n = 0; n < s.labels.action.size(); ++n)
    if (c.action(s.labels.action[n]).kind == world::ActionKind::Pull) pulls.push_back(int(n));
  out.pull_tasks = int(pulls.size());
  if (pulls.size() >= 4) {
    analysis::Points x(long(pulls.size()), s.trained.cols());
    std::vector<std::string> tool_height, height;
    for (size_t i = 0; i < pulls.size(); ++i) {
      x.row(long(i)) = s.trained.row(pulls[i]);
      tool_height.push_back(s.labels.tool[pulls[i]] + " / " + s.labels.action[pulls[i]]);
      height.push_back(s.labels.action[pulls[i]]);
    }
    analysis::KMeansOptions ko;
    ko.k = 4;
    const auto km = analysis::kmeans(x, ko);
    out.pull_purity = analysis::purity(analysis::contingency(analysis::encode_labels(tool_height), analysis::encode_ids(km.labels)));
    const analysis::Labeling h = analysis::encode_labels(height);
    out.pull_height_loo = analysis::loo_nearest_centroid_accuracy(x, h);
    const auto counts = h.counts();
    out.pull_height_majority = double(*std::max_element(counts.begin(), counts.end())) / h.n();
  }
  std::vector<std::pair<std::string, std::vector<std::string>>> factors = {
      {"tool", s.labels.tool}, {"object", s.labels.object}, {"object_class", s.object_class},
      {"action", s.labels.action}, {"effect", s.labels.effect}};
  std::vector<std::string> ec;
  for (const auto& e : s.labels.effect) ec.push_back(effect_class(e));
  factors.push_back({"effect_class", ec});
  out.separation = nlohmann::json::object();
  for (const auto& [name, col] : factors) {
    const analysis::Labeling y = analysis::encode_labels(col);
    if (y.k() < 2) continue;
    const analysis::FactorSeparation fs = analysis::factor_separation(s.trained, y, name);
    out.separation[name] = {{"labels", y.k()}, {"loo_accuracy", fs.loo_accuracy}, {"majority", fs.majority},
                            {"silhouette", fs.has_silhouette ? nlohmann::json(fs.silhouette) : nlohmann::json()}};
  }
  return out;
}

namespace {

struct Played {  // an executed.h5: effect per sequence name
  std::map<std::string, std::string> effect;
  bool present = false;
  std::string missing;
};

Played read_played(const figures::RunDir& run, const std::string& file, const std::string& command) {
  Played p;
  if (!run.has(file)) {
    p.missing = run.path(file) + " is missing (make it with: " + command + ")";
    return p;
  }
  const Labels l = read_dataset(run.path(file), /*with_images=*/false).labels;  // the frames are not needed
  for (size_t n = 0; n < l.name.size(); ++n) p.effect[l.name[n]] = l.effect[n];
  p.present = true;
  return p;
}

// Decoded predicted frames of every recognised sequence: (E, T, H, W, 3).
std::vector<uint8_t> decode_all(const nn::CaeCodec& cae, const mtrnn::Recognized& r, int threads) {
  return cae.decode_u8(r.features.data(), long(r.names.size()) * r.T, threads);
}

std::string letter_of(const std::string& experiment) { return experiment.substr(0, experiment.find('_')); }

}  // namespace

namespace {

// What the verdict of one run reads once and every recognised set is judged against.
struct Judging {
  const figures::RunDir& run;
  const Dataset& eval;
  const world::WorldConfig& c;
  const mtrnn::Checkpoint& ck;
  const nn::CaeCodec& cae;
  const LatentSpace& space;
  const world::Robot& robot;
  int threads;
};

// Training task n recognised without its own Cs(0) (leave-one-out validation): judged against its
// own labels.
SequenceInput validation_input(const Judging& j, const std::string& name, int n) {
  const Labels& l = j.ck.labels;
  if (n < 0 || n >= j.ck.S)
    throw std::runtime_error(j.run.path("recognized_validation.h5") + ": sequence " + std::to_string(n) +
                             " is not a training sequence of model.h5");
  SequenceInput in;
  in.name = name;
  in.set = "validation";
  in.object = l.object[n];
  in.object_class = object_class(j.c, in.object);
  in.performed_action = l.action[n];
  in.observed_effect = l.effect[n];
  in.tool_in_hand = trained_tool_like(j.c, l.tool[n]);
  in.feasible = feasible(j.c, l, in.object_class, in.observed_effect);
  in.acceptable = acceptable(j.c, l, in.object_class, in.observed_effect, l.tool[n], in.performed_action);
  in.acceptable_source = "derived from the training labels (leave-one-out validation)";
  return in;
}

// The latent evidence of point q read in the trained space without training task n.
Evidence leave_one_out_evidence(const Judging& j, int n, const analysis::Points& q) {
  const Labels& l = j.ck.labels;
  analysis::Points rest(j.space.trained.rows() - 1, j.space.trained.cols());
  Labels lr;
  for (long k = 0, i = 0; k < j.space.trained.rows(); ++k) {
    if (k == n) continue;
    rest.row(i++) = j.space.trained.row(k);
    lr.tool.push_back(l.tool[k]), lr.object.push_back(l.object[k]);
    lr.action.push_back(l.action[k]), lr.effect.push_back(l.effect[k]);
    lr.name.push_back(l.name[k]);
  }
  return latent_evidence(make_latent_space(rest, lr, j.c), q)[0];
}

// Evaluation sequence n, recognised as `name` in `set` ("experiment" or "grid"). An experiment
// is judged by its Table II rows when eval.h5 has them (derived_matches: whether the rule derived
// from the training labels gives the same rows), else by the derived rule.
SequenceInput evaluation_input(const Judging& j, const std::string& name, int n, const std::string& set,
                               bool& derived_matches) {
  const Dataset& eval = j.eval;
  const world::WorldConfig& c = j.c;
  if (n < 0 || n >= eval.N)
    throw std::runtime_error(j.run.path("recognized.h5") + ": sequence " + std::to_string(n) + " of " + name +
                             " is not in eval.h5 (" + std::to_string(eval.N) + " sequences)");
  SequenceInput in;
  in.name = name;
  in.set = set;
  in.tool_in_hand = trained_tool_like(c, c.eval_tool.name);
  in.object = eval.labels.object[n];
  in.object_class = object_class(c, in.object);
  in.performed_action = eval.labels.action[n];
  in.observed_effect = eval.labels.effect[n];
  std::vector<Combination> table;
  if (set == "experiment") {
    for (const auto& x : c.experiments)
      if (x.name == in.name && x.goal_unmoved) in.observed_effect = "does not move";
    for (const auto& row : eval.expected)
      if (row.experiment == letter_of(in.name) || row.experiment == in.name) {
        table.push_back({row.tool, class_of_field(c, row.object), row.action, 0});
        in.observed_effect = row.effect;
      }
  }
  in.feasible = feasible(c, j.ck.labels, in.object_class, in.observed_effect);
  const std::vector<Combination> derived =
      acceptable(c, j.ck.labels, in.object_class, in.observed_effect, c.eval_tool.name, in.performed_action);
  if (set != "experiment") {
    in.acceptable = derived;
    in.acceptable_source = "derived from the training labels";
  } else if (!table.empty()) {
    in.acceptable = table;
    in.acceptable_source = "Table II (eval.h5 /experiments/expected)";
    bool same = derived.size() == table.size();
    for (const auto& k : table) same = same && std::find(derived.begin(), derived.end(), k) != derived.end();
    derived_matches = derived_matches && same;
  } else {
    in.acceptable = derived;
    in.acceptable_source = "derived from the training labels (no Table II for this experiment)";
    derived_matches = false;
  }
  return in;
}

// Every sequence of one recognised set: its inputs, then the images, the motion and the execution
// of each, then its verdict into out.sequences.
void judge_set(const Judging& j, const mtrnn::Recognized& r, const std::string& set, const std::string& executed,
               RunVerdict& out, bool& derived_matches) {
  const std::string exec_cmd = command_for(executed, j.run.dir());
  const Played played = read_played(j.run, executed, exec_cmd);
  const std::vector<uint8_t> frames = decode_all(j.cae, r, j.threads);
  const int H = j.cae.config().height, W = j.cae.config().width;
  const size_t per_seq = size_t(r.T) * H * W * 3;
  const bool validation = set == "validation";
  const std::vector<Evidence> lat = validation ? std::vector<Evidence>() : latent_evidence(j.space, r.cs0);
  for (size_t e = 0; e < r.names.size(); ++e) {
    const int n = r.sequence[e];
    const SequenceInput in = validation ? validation_input(j, r.names[e], n)
                                        : evaluation_input(j, r.names[e], n, set, derived_matches);
    Evidence latent = validation ? leave_one_out_evidence(j, n, r.cs0.row(long(e))) : lat[e];
    Evidence img = image_evidence(j.c, frames.data() + e * per_seq, r.T, H, W);
    Evidence mot = motion_evidence(j.c, j.robot, r.joints.data() + e * size_t(r.T) * r.D, r.T);
    std::optional<std::string> ex;
    std::string miss = played.missing;
    if (played.present) {
      auto it = played.effect.find(in.name);
      if (it != played.effect.end()) ex = it->second;
      else miss = in.name + " was not executed (" + exec_cmd + ")";
    }
    out.sequences.push_back(judge(in, latent, std::move(img), std::move(mot), ex, miss));
  }
}

}  // namespace

RunVerdict judge_run(const std::string& dir, int threads) {
  const figures::RunDir run(dir);
  RunVerdict out;
  out.run = dir;
  const Dataset eval = read_dataset(run.require("eval.h5"));
  const world::WorldConfig c = world::parse_config(eval.config_json);
  const mtrnn::Checkpoint ck = mtrnn::load_checkpoint(run.require("model.h5"));
  const nn::CaeCodec cae = nn::CaeCodec::load(run.require("cae.h5"));
  const mtrnn::Recognized rec = mtrnn::read_recognized(run.require("recognized.h5"));
  if (ck.labels.name.size() != size_t(ck.S))
    throw std::runtime_error(run.path("model.h5") + ": /labels has " + std::to_string(ck.labels.name.size()) +
                             " names for " + std::to_string(ck.S) + " Cs(0) rows");
  const LatentSpace space = make_latent_space(ck.cs0().cast<double>(), ck.labels, c);
  out.latent = latent_structure(space, c);
  out.prior_weight = rec.prior_weight;
  out.prior_sigma = rec.prior_sigma;
  const world::Robot robot = world::Robot::nextage();
  out.table_ii_present = !eval.expected.empty();
  if (!out.table_ii_present)
    out.notes.push_back(run.path("eval.h5") + " has no /experiments/expected: the experiments are judged by the "
                        "generalised rule (acceptable combinations derived from the training labels)");
  bool derived_matches = out.table_ii_present;
  const Judging j{run, eval, c, ck, cae, space, robot, threads};
  judge_set(j, rec, "experiment", "executed.h5", out, derived_matches);
  if (run.has("recognized_grid.h5"))
    judge_set(j, mtrnn::read_recognized(run.path("recognized_grid.h5")), "grid", "executed_grid.h5", out, derived_matches);
  else
    out.notes.push_back(run.path("recognized_grid.h5") + " is missing, so there is no detection grid (make it with: " +
                        command_for("recognized_grid.h5", dir) + ")");
  if (run.has("recognized_validation.h5"))
    judge_set(j, mtrnn::read_recognized(run.path("recognized_validation.h5")), "validation", "executed_validation.h5",
              out, derived_matches);
  out.table_ii_derived = derived_matches;
  return out;
}

namespace {

nlohmann::json combos_json(const std::vector<Combination>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& k : v) a.push_back({{"tool", k.tool}, {"object_class", k.object_class}, {"action", k.action}});
  return a;
}

}  // namespace

std::string confusion_markdown(const nlohmann::json& confusion) {
  std::ostringstream o;
  for (const auto& [f, m] : confusion.items()) {
    std::map<std::string, int> cols;  // every detected label, in order
    for (const auto& [truth, row] : m.items())
      for (const auto& [det, n] : row.items()) cols[det] = 0;
    o << "\n**" << f << "**\n\n| truth |";
    for (auto& [c, z] : cols) o << " " << c << " |";
    o << "\n|---|";
    for (size_t i = 0; i < cols.size(); ++i) o << "---|";
    o << "\n";
    for (const auto& [truth, row] : m.items()) {
      o << "| " << truth << " |";
      for (auto& [c, z] : cols) o << " " << (row.contains(c) ? row[c].get<int>() : 0) << " |";
      o << "\n";
    }
  }
  return o.str();
}

nlohmann::json grid_confusion(const RunVerdict& v) {
  nlohmann::json m = nlohmann::json::object();
  for (const auto& s : v.sequences) {
    if (s.in.set != "grid") continue;
    const auto label = [&](const char* f) {
      const Combined& c = s.detected.at(f);
      return c.label.empty() ? c.status : c.label;
    };
    const std::pair<const char*, std::string> truth[] = {
        {"tool", s.in.tool_in_hand}, {"action", s.in.performed_action}, {"effect", s.in.observed_effect}};
    for (const auto& [f, t] : truth) {
      auto& cell = m[f][t][label(f)];
      cell = cell.is_null() ? 1 : cell.get<int>() + 1;
    }
  }
  return m;
}

nlohmann::json to_json(const RunVerdict& v) {
  nlohmann::json seqs = nlohmann::json::array();
  for (const auto& s : v.sequences) {
    nlohmann::json ev = nlohmann::json::object();
    for (const auto& e : s.evidence) {
      nlohmann::json f = nlohmann::json::object();
      for (const auto& [name, r] : e.factors)
        f[name] = {{"label", r.label.empty() ? nlohmann::json() : nlohmann::json(r.label)}, {"decided", r.decided},
                   {"why", r.why}};
      ev[e.kind] = {{"available", e.available}, {"factors", f}, {"detail", e.detail}};
      if (!e.available) ev[e.kind]["missing"] = e.missing;
    }
    nlohmann::json det = nlohmann::json::object();
    for (const auto& [f, c] : s.detected)
      det[f] = {{"label", c.label.empty() ? nlohmann::json() : nlohmann::json(c.label)}, {"status", c.status},
                {"votes", c.votes}, {"voters", c.voters}};
    nlohmann::json agree = nlohmann::json::object();
    for (const auto& [k, a] : s.agreement) agree[k] = a < 0 ? nlohmann::json() : nlohmann::json(a);
    seqs.push_back({{"name", s.in.name}, {"set", s.in.set}, {"object", s.in.object}, {"object_class", s.in.object_class},
                    {"performed_action", s.in.performed_action}, {"tool_in_hand", s.in.tool_in_hand},
                    {"observed_effect", s.in.observed_effect}, {"acceptable", combos_json(s.in.acceptable)},
                    {"acceptable_source", s.in.acceptable_source}, {"feasible", combos_json(s.in.feasible)},
                    {"detected", det}, {"satisfied", s.satisfied}, {"feasible_ok", s.feasible_ok},
                    {"effect_reproduced", s.effect_reproduced}, {"agreement", agree},
                    {"distance_relative", s.distance_relative}, {"evidence", ev}});
  }
  return {{"format", "cslens-verdict"}, {"format_version", 1}, {"run", v.run},
          {"recognition", {{"prior_weight", v.prior_weight}, {"prior_sigma", v.prior_sigma}}},
          {"table_ii_present", v.table_ii_present}, {"table_ii_derived", v.table_ii_derived},
          {"latent", {{"pull_purity", v.latent.pull_purity}, {"pull_height_loo", v.latent.pull_height_loo},
                      {"pull_height_majority", v.latent.pull_height_majority}, {"pull_tasks", v.latent.pull_tasks},
                      {"separation", v.latent.separation}}},
          {"sequences", seqs}, {"grid_confusion", grid_confusion(v)}, {"notes", v.notes}};
}

namespace {

std::string cell(const Reading& r) {
  if (r.label.empty()) return "–";
  return r.decided ? r.label : "(" + r.label + ")";
}

std::string detected_cell(const Combined& c) {
  if (c.label.empty()) return c.status;
  return c.label + " (" + std::to_string(c.votes) + "/" + std::to_string(c.voters) + ")";
}

// One sequence's section: its verdict, the acceptable combinations, and every evidence's readings.
void sequence_markdown(std::ostringstream& o, const SequenceVerdict& s) {
  char buf[256];
  std::string acc;
  for (const auto& k : s.in.acceptable) acc += (acc.empty() ? "" : "; ") + k.tool + ", " + k.object_class + ", " + k.action;
  std::string by;
  for (const auto& e : s.evidence) {
    const double a = s.agreement.at(e.kind);
    if (a < 0) continue;
    std::snprintf(buf, sizeof buf, "%s %.0f %%", e.kind.c_str(), 100 * a);
    by += (by.empty() ? "" : ", ") + std::string(buf);
  }
  o << "### " << s.in.name << ": " << (s.satisfied ? "condition satisfied" : "condition not satisfied")
    << (s.effect_reproduced ? ", effect reproduced" : ", effect not reproduced") << "\n\n"
    << "Acceptable (" << s.in.acceptable_source << "): " << acc << ". Agreement with the detection: "
    << (by.empty() ? "none" : by) << ".\n\n"
    << "| evidence | tool | object class | action | effect | what it saw |\n|---|---|---|---|---|---|\n";
  for (const auto& e : s.evidence) {
    o << "| " << e.kind;
    std::string why;
    for (const auto& f : kFactors) {
      auto it = e.factors.find(f);
      o << " | " << (it == e.factors.end() ? "" : cell(it->second));
      if (it != e.factors.end() && !it->second.why.empty()) why += (why.empty() ? "" : "; ") + f + ": " + it->second.why;
    }
    if (!e.available) why = e.missing;
    o << " | " << why << " |\n";
  }
  o << "\n";
}

}  // namespace

std::string to_markdown(const RunVerdict& v) {
  std::ostringstream o;
  char buf[256];
  o << "# Verdict: " << v.run << "\n\n";
  std::snprintf(buf, sizeof buf, "Recognition: prior weight %g, width %g (0: eq. (7) alone, the paper's method).\n\n",
                v.prior_weight, v.prior_sigma);
  o << buf;
  for (const std::string set : {"experiment", "grid", "validation"}) {
    int n = 0, ok = 0;
    for (const auto& s : v.sequences) n += s.in.set == set, ok += s.in.set == set && s.satisfied;
    if (n == 0) continue;
    o << (set == "experiment" ? "## Experiments (Table II)\n\n"
          : set == "grid"     ? "## Detection grid (each recorded evaluation task, from its own final frame)\n\n"
                              : "## Validation (each training task from its own final frame, without its own Cs(0))\n\n");
    o << "| sequence | observed | detected tool | object class | action | effect | condition | distance / spacing |\n"
         "|---|---|---|---|---|---|---|---|\n";
    for (const auto& s : v.sequences) {
      if (s.in.set != set) continue;
      const auto& d = s.detected;
      std::snprintf(buf, sizeof buf, "%.2f", s.distance_relative);
      o << "| " << s.in.name << " | " << s.in.object_class << ", " << s.in.observed_effect << " | "
        << detected_cell(d.at("tool")) << " | " << detected_cell(d.at("object_class")) << " | "
        << detected_cell(d.at("action")) << " | " << detected_cell(d.at("effect")) << " | "
        << (s.satisfied ? "**satisfied**" : "not satisfied") << " | " << buf << " |\n";
    }
    o << "\n" << ok << " of " << n << " satisfied.\n\n";
    for (const auto& s : v.sequences)
      if (s.in.set == set) sequence_markdown(o, s);
  }
  o << "Cells in parentheses are readings that were not decided (evidence.hpp states the rules).\n\n";
  // The detection grid's confusion per factor: truth (the task recorded) against the detection.
  const nlohmann::json conf = grid_confusion(v);
  if (!conf.empty()) {
    o << "## Detection grid: confusion per factor (rows: the recorded task, columns: the detection)\n";
    o << confusion_markdown(conf);
    o << "\n";
  }
  o << "## Latent structure of the trained Cs(0)\n\n";
  std::snprintf(buf, sizeof buf,
                "Pull tasks (%d): k-means (k = 4) purity against (tool, pull height) %.2f; leave-one-out "
                "nearest-centroid accuracy of the pull height %.2f (majority %.2f).\n\n",
                v.latent.pull_tasks, v.latent.pull_purity, v.latent.pull_height_loo, v.latent.pull_height_majority);
  o << buf << "| factor | labels | leave-one-out accuracy | majority | silhouette |\n|---|---|---|---|---|\n";
  for (const auto& [f, j] : v.latent.separation.items()) {
    std::snprintf(buf, sizeof buf, "| %s | %d | %.2f | %.2f | %s |\n", f.c_str(), j["labels"].get<int>(),
                  j["loo_accuracy"].get<double>(), j["majority"].get<double>(),
                  j["silhouette"].is_null() ? "–" : std::to_string(j["silhouette"].get<double>()).substr(0, 5).c_str());
    o << buf;
  }
  if (!v.notes.empty()) {
    o << "\n## Notes\n\n";
    for (const auto& n : v.notes) o << "- " << n << "\n";
  }
  return o.str();
}

}  // namespace cslens::verdict
