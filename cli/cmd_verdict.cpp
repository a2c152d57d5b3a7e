// cslens verdict: whether a run reproduced the paper's Table II, for every recognised sequence, by
// four kinds of evidence side by side (verdict/verdict.hpp). Writes RUN/verdict.md and verdict.json.
#include <cstdio>

#include "commands.hpp"
#include "core/text_file.hpp"
#include "verdict/verdict.hpp"

namespace cslens::cli {

namespace {

struct VerdictOptions {
  std::string run, md, json_out;
  int threads = 2;
  bool json = false;
};

void run(const VerdictOptions& o) {
  const verdict::RunVerdict v = verdict::judge_run(o.run, o.threads);
  const std::string md = verdict::to_markdown(v);
  const std::string js = verdict::to_json(v).dump(1);
  write_text_file(o.md.empty() ? o.run + "/verdict.md" : o.md, md);
  write_text_file(o.json_out.empty() ? o.run + "/verdict.json" : o.json_out, js);
  if (o.json) {
    std::printf("%s\n", js.c_str());
    return;
  }
  std::printf("%s", md.c_str());
}

}  // namespace

void add_verdict(CLI::App& app) {
  auto o = std::make_shared<VerdictOptions>();
  auto* c = app.add_subcommand("verdict", "Judge a run against the paper's Table II by four kinds of evidence");
  c->add_option("--run", o->run, "run directory (cslens reproduce --out)")->required();
  c->add_option("--md", o->md, "Markdown verdict to write (default RUN/verdict.md)");
  c->add_option("--out", o->json_out, "JSON verdict to write (default RUN/verdict.json; verdict.md beside it)");
  c->add_option("--json-out", o->json_out, "the old name of --out")->group("");  // hidden alias, one version
  c->add_option("--threads", o->threads, "threads for decoding the predicted frames")->capture_default_str()->check(CLI::Range(1, 256));
  c->add_flag("--json", o->json, "print the JSON verdict instead of the Markdown one");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
