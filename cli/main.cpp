// cslens: train, analyse and visualise the CAE + MTRNN tool-use model.
#include <H5Cpp.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <set>
#include <string>

#include "commands.hpp"
#include "core/ranks.hpp"

int main(int argc, char** argv) {
  try {
    cslens::ranks::init(&argc, &argv);  // under mpirun: this process is one rank of the run
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cslens: error: %s\n", e.what());
    return 1;
  }
  if (cslens::ranks::size() > 1) {  // only the commands that share their work may run as ranks
    const std::set<std::string> shared = {"train-cae", "train-mtrnn", "recognize", "sweep"};
    std::string cmd;
    for (int i = 1; i < argc && cmd.empty(); ++i)
      if (argv[i][0] != '-') cmd = argv[i];
    if (!shared.count(cmd)) {
      std::string names;
      for (const std::string& s : shared) names += (names.empty() ? "" : ", ") + s;
      if (cslens::ranks::root())
        std::fprintf(stderr,
                     "cslens: error: cslens %s runs in one process, but mpirun started %d ranks; of the commands, "
                     "%s share their work over MPI ranks: run cslens %s without mpirun\n",
                     cmd.c_str(), cslens::ranks::size(), names.c_str(), cmd.c_str());
      cslens::ranks::finalize();
      return 1;
    }
  }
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
  // Every error ends here as one message and exit code 1, whatever threw it: HDF5's C++ exceptions
  // do not derive from std::exception. The exit skips the libraries' clean-up: a file whose writing
  // failed (a full disk) stays open inside HDF5, and its clean-up at exit would flush it again and
  // crash. Every output is renamed into place only after a clean close, so nothing is lost.
  auto fail = [&](const std::string& what) {
    const std::string cmd = app.get_subcommands().empty() ? "" : " " + app.get_subcommands()[0]->get_name();
    const std::string who = cslens::ranks::size() > 1 ? " (rank " + std::to_string(cslens::ranks::rank()) + ")" : "";
    std::fprintf(stderr, "cslens%s%s: error: %s\n", cmd.c_str(), who.c_str(), what.c_str());
    std::fflush(nullptr);
    cslens::ranks::abort(1);  // every rank ends with this one (a single process: _Exit)
    return 1;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    if (rc != 0) cslens::ranks::abort(rc);
    cslens::ranks::finalize();
    return rc;
  } catch (const std::exception& e) {
    return fail(e.what());
  } catch (const H5::Exception& e) {
    return fail("HDF5: " + e.getDetailMsg() + (e.getFuncName().empty() ? "" : " (in " + e.getFuncName() + ")"));
  } catch (...) {
    return fail("an unexpected error that carries no message");
  }
  cslens::ranks::finalize();
  return 0;
}
