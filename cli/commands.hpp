// Each command adds its sub-command to the app; its callback runs the work and throws on error.
// main() turns exceptions into "cslens <command>: error: ..." and a non-zero exit code.
#pragma once
#include <CLI/CLI.hpp>

namespace cslens::cli {

void add_simulate(CLI::App& app);
void add_execute(CLI::App& app);   // world: cmd_execute.cpp
void add_reproduce(CLI::App& app); // the whole pipeline: cmd_reproduce.cpp
void add_train_mtrnn(CLI::App& app);
void add_recognize(CLI::App& app);
void add_generate(CLI::App& app);
void add_pca(CLI::App& app);      // analysis: cmd_pca.cpp
void add_cluster(CLI::App& app);  // analysis: cmd_cluster.cpp
void add_score(CLI::App& app);    // analysis: cmd_score.cpp
void add_place(CLI::App& app);    // analysis: cmd_place.cpp
void add_report(CLI::App& app);   // analysis: cmd_report.cpp
void add_train_cae(CLI::App& app);  // CAE: cmd_train_cae.cpp
void add_encode(CLI::App& app);     // CAE: cmd_encode.cpp
void add_decode(CLI::App& app);     // CAE: cmd_decode.cpp
void add_figures(CLI::App& app);    // figures: cmd_figures.cpp
void add_frames(CLI::App& app);     // figures: cmd_frames.cpp
void add_verdict(CLI::App& app);    // verdict: cmd_verdict.cpp
void add_sweep(CLI::App& app);      // seeds: cmd_sweep.cpp
void add_export(CLI::App& app);     // notebooks-export: cmd_export.cpp


}  // namespace cslens::cli
