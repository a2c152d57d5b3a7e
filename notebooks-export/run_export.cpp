#include "notebooks-export/run_export.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/run_layout.hpp"
#include "core/dataset.hpp"
#include "mtrnn/generation.hpp"
#include "mtrnn/results_io.hpp"
#include "nn/codec.hpp"

namespace cslens::exports {
namespace {

using mtrnn::MatR;

// j[key] when it is a string, else "" (the verdict writes null for an undecided label).
std::string str(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}

// The verdict's detection per (set, name), when the run has verdict.json.
struct Detection {
  std::string tool, object_class, action, effect, condition;
};
std::map<std::string, Detection> read_detections(const figures::RunDir& run) {
  std::map<std::string, Detection> out;
  if (!run.has("verdict.json")) return out;
  std::ifstream in(run.path("verdict.json"));
  const nlohmann::json v = nlohmann::json::parse(in, nullptr, false);
  if (v.is_discarded() || !v.contains("sequences")) return out;
  for (const auto& s : v["sequences"]) {
    Detection d;
    const nlohmann::json det = s.contains("detected") ? s["detected"] : nlohmann::json::object();
    auto label = [&](const char* f) { return det.contains(f) ? str(det[f], "label") : std::string(); };
    d.tool = label("tool"), d.object_class = label("object_class"), d.action = label("action"), d.effect = label("effect");
    d.condition = s.contains("satisfied") && s["satisfied"].is_boolean() && s["satisfied"].get<bool>() ? "satisfied" : "not satisfied";
    out[str(s, "set") + "/" + str(s, "name")] = d;
  }
  return out;
}

// Closed-loop generation from (Cs(0), IO(0)) of B sequences, recording every step's states.
void generate_states(const mtrnn::Checkpoint& ck, const MatR<double>& cs0, const MatR<double>& io0,
                     std::vector<Sequence*> out) {
  const int B = int(cs0.rows()), T = ck.T, IO = ck.arch.n_io, Cf = ck.arch.n_cf, Cs = ck.arch.n_cs;
  const mtrnn::Vec<double> theta = ck.theta_double();
  mtrnn::ParamsView<double> p(theta.data(), ck.arch.N());
  mtrnn::Trajectory<double> tr;
  mtrnn::forward<double>(ck.arch, p, cs0, io0, 0.0, T, tr);
  const int F = ck.norm.F(), D = ck.norm.D();
  std::vector<float> f(F), j(D);
  for (int b = 0; b < B; ++b) {
    Sequence& s = *out[b];
    s.features.resize(size_t(T) * F);
    s.cf.resize(size_t(T) * Cf);
    s.cs.resize(size_t(T) * Cs);
    s.cs_u.resize(size_t(T) * Cs);
    for (int t = 0; t < T; ++t) {
      const auto y = tr.Y.row(long(t) * B + b);
      // Frame 0 is IO(0) itself, as in generation.hpp.
      const mtrnn::Vec<double> io = t == 0 ? mtrnn::Vec<double>(io0.row(b).transpose()) : mtrnn::Vec<double>(y.head(IO).transpose());
      ck.norm.unscale_rows(io.data(), 1, f.data(), j.data());
      std::copy(f.begin(), f.end(), s.features.begin() + size_t(t) * F);
      for (int i = 0; i < Cf; ++i) s.cf[size_t(t) * Cf + i] = float(y(IO + i));
      for (int i = 0; i < Cs; ++i) {
        const double v = y(IO + Cf + i);
        s.cs[size_t(t) * Cs + i] = float(v);
        // u = atanh(y); at t = 0 the state is Cs(0) itself (exact, not recovered through tanh).
        s.cs_u[size_t(t) * Cs + i] = t == 0 ? cs0(b, i) : std::atanh(std::clamp(v, -1 + 1e-15, 1 - 1e-15));
      }
    }
  }
}

std::vector<uint8_t> frame_copy(const uint8_t* f, size_t n) { return std::vector<uint8_t>(f, f + n); }

}  // namespace

int RunExport::count(const std::string& kind) const {
  return int(std::count_if(seqs.begin(), seqs.end(), [&](const Sequence& s) { return s.kind == kind; }));
}

std::vector<std::string> categorical_palette(size_t n) {
  // Okabe & Ito (2008), black last; then Paul Tol's "muted" scheme.
  static const std::vector<std::string> p{"#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00",
                                          "#CC79A7", "#000000", "#332288", "#88CCEE", "#44AA99", "#117733",
                                          "#999933", "#DDCC77", "#CC6677", "#882255", "#AA4499", "#DDDDDD"};
  std::vector<std::string> out;
  for (size_t i = 0; i < n; ++i) out.push_back(p[i % p.size()]);
  return out;
}

namespace {

// What gather reads once: the model, the recordings and the CAE, with a note for each that is
// missing.
struct Sources {
  const figures::RunDir& run;
  const mtrnn::Checkpoint& ck;
  std::unique_ptr<Dataset> world, eval;
  std::unique_ptr<nn::CaeCodec> cae;
  std::map<std::string, Detection> detections;
};

void note_missing(RunExport& r, const figures::RunDir& run, const std::string& file, const std::string& what) {
  r.notes.push_back(what + " left out: " + run.path(file) + " is missing; make it with: " + command_for(file, run.dir()));
}

// Trained Cs(0): labels, recorded frames, generated states.
void add_trained(RunExport& r, const Sources& src) {
  const mtrnn::Checkpoint& ck = src.ck;
  const size_t fs = size_t(r.H) * r.W * 3;
  const MatR<double> cs0 = ck.cs0().cast<double>();
  for (int n = 0; n < ck.S; ++n) {
    Sequence s;
    s.name = ck.labels.name[n], s.tool = ck.labels.tool[n], s.object = ck.labels.object[n];
    s.action = ck.labels.action[n], s.effect = ck.labels.effect[n];
    s.kind = "trained", s.set = "trained", s.source = "model.h5";
    s.cs0.assign(cs0.row(n).data(), cs0.row(n).data() + cs0.cols());
    const Dataset* world = src.world.get();
    if (world && n < world->N && world->T == r.T) {
      s.goal = frame_copy(world->frame(n, r.T - 1), fs);
      for (int t : r.steps) s.frames.insert(s.frames.end(), world->frame(n, t), world->frame(n, t) + fs);
    }
    r.seqs.push_back(std::move(s));
  }
  std::vector<Sequence*> ptrs;
  for (auto& s : r.seqs) ptrs.push_back(&s);
  generate_states(ck, cs0, ck.io0, ptrs);
}

// Recognised sequence e of `set` read from `file`: its labels and goal from the recording it came
// from, the verdict's detections, its predicted frames at r.steps.
Sequence recognised_sequence(const RunExport& r, const Sources& src, const mtrnn::Recognized& rec, size_t e,
                             const std::string& set, const std::string& file, int threads) {
  const size_t fs = size_t(r.H) * r.W * 3;
  const Dataset* from = set == "validation" ? src.world.get() : src.eval.get();
  Sequence s;
  s.name = rec.names[e], s.kind = "recognised", s.set = set, s.source = file;
  s.cs0.assign(rec.cs0.row(long(e)).data(), rec.cs0.row(long(e)).data() + r.n_cs);
  const int q = rec.sequence[e];
  if (from && q >= 0 && q < from->N) {
    s.tool = from->labels.tool[q], s.object = from->labels.object[q];
    s.action = from->labels.action[q], s.effect = from->labels.effect[q];
    if (set == "experiment") {
      auto it = std::find(from->experiment_name.begin(), from->experiment_name.end(), s.name);
      if (it != from->experiment_name.end() && from->H == r.H && from->W == r.W)
        s.goal = frame_copy(from->goal_images.data() + size_t(it - from->experiment_name.begin()) * fs, fs);
    } else if (from->H == r.H && from->W == r.W) {
      s.goal = frame_copy(from->frame(q, from->T - 1), fs);
    }
  }
  auto d = src.detections.find(set + "/" + s.name);
  if (d != src.detections.end()) {
    s.detected_tool = d->second.tool, s.detected_object_class = d->second.object_class;
    s.detected_action = d->second.action, s.detected_effect = d->second.effect, s.condition = d->second.condition;
  }
  const nn::CaeCodec* cae = src.cae.get();
  if (cae && cae->features() == rec.F && cae->config().height == r.H && cae->config().width == r.W) {
    std::vector<float> f;
    for (int t : r.steps) f.insert(f.end(), rec.features.begin() + size_t(e * rec.T + t) * rec.F,
                                   rec.features.begin() + size_t(e * rec.T + t + 1) * rec.F);
    s.frames = cae->decode_u8(f.data(), long(r.steps.size()), threads);
    s.frames_predicted = true;
  }
  return s;
}

// Recognised Cs(0), set by set.
void add_recognised(RunExport& r, const Sources& src, int threads) {
  struct SetFile { const char* file; const char* set; const char* what; };
  for (const SetFile& sf : {SetFile{"recognized.h5", "experiment", "the recognised experiments (A, B)"},
                            SetFile{"recognized_grid.h5", "grid", "the detection grid"},
                            SetFile{"recognized_validation.h5", "validation", "the validation set"}}) {
    if (!src.run.has(sf.file)) {
      note_missing(r, src.run, sf.file, sf.what);
      continue;
    }
    const mtrnn::Recognized rec = mtrnn::read_recognized(src.run.path(sf.file));
    if (rec.cs0.cols() != r.n_cs || rec.io0.cols() != src.ck.arch.n_io || rec.T != r.T)
      throw std::runtime_error(src.run.path(sf.file) + ": its Cs(0) (" + std::to_string(rec.cs0.cols()) + " nodes, " +
                               std::to_string(rec.T) + " steps) does not fit model.h5 (" + std::to_string(r.n_cs) +
                               ", " + std::to_string(r.T) + ")");
    const size_t first = r.seqs.size();
    for (size_t e = 0; e < rec.names.size(); ++e)
      r.seqs.push_back(recognised_sequence(r, src, rec, e, sf.set, sf.file, threads));
    std::vector<Sequence*> ptrs;
    for (size_t i = first; i < r.seqs.size(); ++i) ptrs.push_back(&r.seqs[i]);
    generate_states(src.ck, rec.cs0, rec.io0, ptrs);
  }
}

// A PCA basis fitted on the trained tasks `rows`, with every point and trajectory in it.
void add_basis(RunExport& r, const MatR<double>& cs0, const std::string& name, const std::string& title,
               const std::vector<int>& rows) {
  if (rows.size() < 2) return;
  analysis::Points X(long(rows.size()), r.n_cs);
  for (size_t i = 0; i < rows.size(); ++i) X.row(long(i)) = cs0.row(rows[i]);
  Basis b;
  b.name = name, b.title = title;
  b.pca = analysis::fit_pca(X);
  analysis::Points all(long(r.seqs.size()), r.n_cs);
  for (size_t i = 0; i < r.seqs.size(); ++i)
    all.row(long(i)) = Eigen::Map<const Eigen::RowVectorXd>(r.seqs[i].cs0.data(), r.n_cs);
  b.scores = b.pca.transform(all);
  for (const auto& s : r.seqs)
    b.trajectory.push_back(b.pca.transform(Eigen::Map<const analysis::Points>(s.cs_u.data(), r.T, r.n_cs)));
  r.bases.push_back(std::move(b));
}

}  // namespace

RunExport gather(const figures::RunDir& run, const GatherOptions& o) {
  RunExport r;
  r.dir = run.dir();
  const mtrnn::Checkpoint ck = mtrnn::load_checkpoint(run.require("model.h5"));
  r.T = ck.T, r.F = ck.norm.F(), r.n_cf = ck.arch.n_cf, r.n_cs = ck.arch.n_cs;
  r.steps = o.steps;
  if (r.steps.empty())
    for (int k = 0; k < 8; ++k) r.steps.push_back(int(std::lround(double(k) * (r.T - 1) / 7)));
  r.steps.erase(std::unique(r.steps.begin(), r.steps.end()), r.steps.end());
  for (int t : r.steps)
    if (t < 0 || t >= r.T)
      throw std::invalid_argument("export: step " + std::to_string(t) + " outside 0.." + std::to_string(r.T - 1));

  Sources src{run, ck, nullptr, nullptr, nullptr, read_detections(run)};
  if (run.has("world.h5")) src.world = std::make_unique<Dataset>(read_dataset(run.path("world.h5")));
  else note_missing(r, run, "world.h5", "recorded frames of the trained tasks");
  if (run.has("eval.h5")) src.eval = std::make_unique<Dataset>(read_dataset(run.path("eval.h5")));
  if (run.has("cae.h5")) src.cae = std::make_unique<nn::CaeCodec>(nn::CaeCodec::load(run.path("cae.h5")));
  else note_missing(r, run, "cae.h5", "predicted frames of the recognised points");
  if (src.world) r.H = src.world->H, r.W = src.world->W, r.dt = src.world->dt;
  else if (src.cae) r.H = src.cae->config().height, r.W = src.cae->config().width;

  add_trained(r, src);
  add_recognised(r, src, o.threads);
  if (run.has("recognized.h5") && !run.has("verdict.json")) note_missing(r, run, "verdict.json", "the verdict's detections");

  // The PCA bases of the figures: Fig. 9's (the pull tasks) and all trained tasks.
  const MatR<double> cs0 = ck.cs0().cast<double>();
  std::vector<int> pull, every;
  for (int n = 0; n < ck.S; ++n) {
    every.push_back(n);
    if (r.seqs[n].action.rfind("pull", 0) == 0) pull.push_back(n);
  }
  add_basis(r, cs0, "pull", "PCA of the " + std::to_string(pull.size()) + " pull tasks (Fig. 9's basis)", pull);
  add_basis(r, cs0, "all", "PCA of all " + std::to_string(ck.S) + " trained tasks", every);
  return r;
}

}  // namespace cslens::exports
