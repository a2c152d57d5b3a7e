// cslens export notebook|projector|html: a run as a Jupyter notebook, a TensorBoard projector export
// or a self-contained HTML explorer (notebooks-export/). A part whose file the run lacks is left out
// with a note in the output and a message naming the file and the command that makes it.
#include <cstdio>

#include "commands.hpp"
#include "figures/run_dir.hpp"
#include "notebooks-export/html.hpp"
#include "notebooks-export/notebook.hpp"
#include "notebooks-export/projector.hpp"
#include "notebooks-export/run_export.hpp"

namespace cslens::cli {

namespace {

struct ExportOptions {
  std::string run, out;
  int threads = 2, thumbnail = 0;
};

void tell_left_out(const char* what, const std::vector<std::string>& notes) {
  for (const auto& n : notes) std::fprintf(stderr, "cslens export %s: %s\n", what, n.c_str());
}

void notebook(const ExportOptions& o) {
  const figures::RunDir run(o.run);
  exports::NotebookOptions no;
  no.out = o.out;
  const auto r = exports::write_notebook(run, no);
  tell_left_out("notebook", r.left_out);
  std::printf("wrote %s (%d cells; open it with Jupyter, or run: jupyter nbconvert --execute --to notebook %s)\n",
              r.path.c_str(), r.cells, r.path.c_str());
}

void projector(const ExportOptions& o) {
  const figures::RunDir run(o.run);
  const auto r = exports::gather(run, {{}, o.threads});
  tell_left_out("projector", r.notes);
  const std::string out = o.out.empty() ? run.path("projector") : o.out;
  exports::ProjectorOptions po;
  po.thumbnail = o.thumbnail;
  const auto files = exports::write_projector(r, out, po);
  std::printf("wrote %s/projector_config.pbtxt and %zu files: %d Cs(0) points (%d trained, %d recognised), %d steps\n"
              "view: tensorboard --logdir %s (Projector tab), or load tensors.tsv and metadata.tsv in the standalone projector\n",
              out.c_str(), files.size(), int(r.seqs.size()), r.count("trained"), r.count("recognised"),
              int(r.seqs.size()) * r.T, out.c_str());
}

void html(const ExportOptions& o) {
  const figures::RunDir run(o.run);
  const auto r = exports::gather(run, {{}, o.threads});
  tell_left_out("html", r.notes);
  const std::string out = o.out.empty() ? run.path("report.html") : o.out;
  exports::write_html(r, run, out);
  std::printf("wrote %s (%d points; open it in any browser, no server needed)\n", out.c_str(), int(r.seqs.size()));
}

}  // namespace

void add_export(CLI::App& app) {
  auto* c = app.add_subcommand("export", "Export a run: a Jupyter notebook, a TensorBoard projector, an HTML explorer");
  c->require_subcommand(1);
  struct Kind { const char* name; const char* help; const char* out; void (*fn)(const ExportOptions&); };
  for (const Kind& k : {Kind{"notebook", "an nbformat 4.5 notebook that re-plots every figure from the run's HDF5 files", "RUN/report.ipynb", notebook},
                        Kind{"projector", "TensorBoard's projector files: Cs(0) with metadata and sprite, and every step's states", "RUN/projector", projector},
                        Kind{"html", "one self-contained HTML page: verdict, figures and an interactive Cs(0) explorer", "RUN/report.html", html}}) {
    auto o = std::make_shared<ExportOptions>();
    auto* s = c->add_subcommand(k.name, k.help);
    s->add_option("--run", o->run, "run directory (cslens reproduce --out)")->required();
    s->add_option("--out", o->out, std::string("output (default ") + k.out + ")");
    if (std::string(k.name) != "notebook")
      s->add_option("--threads", o->threads, "threads for decoding predicted frames")->capture_default_str()->check(CLI::Range(1, 256));
    if (std::string(k.name) == "projector")
      s->add_option("--thumbnail", o->thumbnail, "sprite thumbnail side in px (default: the frame's longer side)")->check(CLI::Range(0, 1024));
    auto fn = k.fn;
    s->callback([o, fn] { fn(*o); });
  }
}

}  // namespace cslens::cli
