#include "core/run_layout.hpp"

namespace cslens {

std::vector<RunStage> run_stages(const std::string& d, bool play) {
  const std::string p = d + "/";
  std::vector<RunStage> s;
  // simulate writes play.h5 last (when it writes it at all), so it is the file that says it finished
  s.push_back({"simulate", {"simulate", "--out", d, "--preview", p + "preview"}, play ? "play.h5" : "eval.h5",
               play ? std::vector<std::string>{"world.h5", "eval.h5"} : std::vector<std::string>{"world.h5"}, {}, "", false, true});
  {
    RunStage cae{"train-cae", {"train-cae", "--dataset", p + "world.h5", "--out", p + "cae.h5"}, "cae.h5", {}, {"world.h5"}, "", true, true};
    if (play) cae.args.insert(cae.args.end(), {"--extra", p + "play.h5"}), cae.needs.push_back("play.h5");
    s.push_back(cae);
  }
  s.push_back({"encode", {"encode", "--cae", p + "cae.h5", "--dataset", p + "world.h5", "--out", p + "features.h5"},
               "features.h5", {}, {"cae.h5", "world.h5"}, "", false});
  s.push_back({"encode-eval",
               {"encode", "--cae", p + "cae.h5", "--dataset", p + "eval.h5", "--bounds", p + "features.h5", "--out",
                p + "eval_features.h5"},
               "eval_features.h5", {}, {"cae.h5", "eval.h5", "features.h5"}, "", false});
  s.push_back({"train-mtrnn", {"train-mtrnn", "--features", p + "features.h5", "--out", p + "model.h5"}, "model.h5", {},
               {"features.h5"}, "", true, true});
  // recognize: the experiments from their goal images; recognize-grid: every recorded evaluation
  // task from its own final frame (the detection grid of the verdict); recognize-validation: every
  // training task from its own final frame without its own Cs(0), the data on which settings may
  // be chosen.
  for (const std::string which : {"", "grid", "validation"}) {
    const std::string out = "recognized" + (which.empty() ? "" : "_" + which) + ".h5";
    const std::string from = which == "validation" ? "features.h5" : "eval_features.h5";
    RunStage r{which.empty() ? "recognize" : "recognize-" + which,
               {"recognize", "--model", p + "model.h5", "--features", p + from, "--out", p + out}, out, {}, {"model.h5", from}, "", false};
    if (!which.empty()) r.args.insert(r.args.end(), {"--targets", "recorded"});
    if (which == "validation") r.args.push_back("--leave-one-out");
    s.push_back(r);
  }
  s.push_back({"generate", {"generate", "--model", p + "model.h5", "--recognized", p + "recognized.h5", "--out", p + "generated.h5"},
               "generated.h5", {}, {"model.h5", "recognized.h5", "cae.h5"}, "", false});
  s.push_back({"generate-training", {"generate", "--model", p + "model.h5", "--features", p + "features.h5", "--out",
                                     p + "generated_training.h5"},
               "generated_training.h5", {}, {"model.h5", "features.h5", "cae.h5"}, "", false});
  for (const std::string which : {"", "grid", "validation"}) {
    const std::string suffix = which.empty() ? "" : "_" + which;
    s.push_back({which.empty() ? "execute" : "execute-" + which,
                 {"execute", "--generated", p + "recognized" + suffix + ".h5", "--out", p + "executed" + suffix + ".h5"},
                 "executed" + suffix + ".h5", {}, {"recognized" + suffix + ".h5"}, "", false});
  }
  s.push_back({"report", {"report", "--model", p + "model.h5", "--purity", "--out", p + "report.json"}, "report.json",
               {"report.md"}, {"model.h5"}, "report.md", false});
  s.push_back({"place", {"place", "--model", p + "model.h5", "--recognized", p + "recognized.h5", "--json"}, "placement.json",
               {}, {"model.h5", "recognized.h5"}, "placement.json", false});
  const std::vector<std::string> results = {"world.h5", "eval.h5", "cae.h5", "model.h5", "recognized.h5",
                                            "recognized_grid.h5", "recognized_validation.h5", "executed.h5",
                                            "executed_grid.h5", "executed_validation.h5"};
  auto plus = [](std::vector<std::string> v, std::initializer_list<std::string> more) {
    v.insert(v.end(), more);
    return v;
  };
  s.push_back({"verdict", {"verdict", "--run", d}, "verdict.json", {"verdict.md"}, results, "", false});
  s.push_back({"figures", {"figures", "--run", d, "--out", p + "figures"}, "figures/README.md", {},
               plus(results, {"generated.h5", "verdict.json"}), "", false});
  // The exports last: the notebook and the page inline the figures.
  const std::vector<std::string> exported =
      plus(results, {"generated.h5", "report.json", "placement.json", "verdict.json", "figures/README.md"});
  s.push_back({"export-notebook", {"export", "notebook", "--run", d}, "report.ipynb", {}, exported, "", false});
  s.push_back({"export-projector", {"export", "projector", "--run", d}, "projector/projector_config.pbtxt", {},
               plus(results, {"verdict.json"}), "", false});
  s.push_back({"export-html", {"export", "html", "--run", d}, "report.html", {}, exported, "", false});
  return s;
}

std::string command_line(const std::vector<std::string>& args) {
  std::string line = "cslens";
  for (auto& a : args) line += " " + (a.find_first_of(" \"'") == std::string::npos ? a : "\"" + a + "\"");
  return line;
}

std::string command_for(const std::string& file, const std::string& dir) {
  for (const RunStage& s : run_stages(dir)) {
    bool writes = s.output == file;
    for (const auto& f : s.also) writes = writes || f == file;
    if (!writes) continue;
    std::string line = command_line(s.args);
    if (!s.stdout_to.empty()) line += " > " + dir + "/" + s.stdout_to;
    return line;
  }
  return "cslens reproduce --out " + dir;
}

}  // namespace cslens
