// cslens: train, analyse and visualise the CAE + MTRNN tool-use model.
#include <cstdio>
#include <exception>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cslens: CAE + MTRNN tool-use model, its world, and its latent space"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "cslens 0.1.0");
  cslens::cli::add_simulate(app);
  cslens::cli::add_execute(app);
  cslens::cli::add_reproduce(app);
  cslens::cli::add_train_mtrnn(app);
  cslens::cli::add_recognize(app);
  cslens::cli::add_generate(app);
  cslens::cli::add_pca(app);
  cslens::cli::add_cluster(app);
  cslens::cli::add_score(app);
  cslens::cli::add_place(app);
  cslens::cli::add_report(app);
  cslens::cli::add_train_cae(app);
  cslens::cli::add_encode(app);
  cslens::cli::add_decode(app);
  cslens::cli::add_figures(app);
  cslens::cli::add_frames(app);
  cslens::cli::add_verdict(app);
  cslens::cli::add_sweep(app);
  cslens::cli::add_export(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::string cmd = app.get_subcommands().empty() ? "" : " " + app.get_subcommands()[0]->get_name();
    std::fprintf(stderr, "cslens%s: error: %s\n", cmd.c_str(), e.what());
    return 1;
  }
  return 0;
}
