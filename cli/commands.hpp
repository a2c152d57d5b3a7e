// Each command adds its sub-command to the app; its callback runs the work and throws on error.
// main() turns exceptions into "cslens <command>: error: ..." and a non-zero exit code.
#pragma once
#include <CLI/CLI.hpp>

namespace cslens::cli {

void add_simulate(CLI::App& app);
void add_train_mtrnn(CLI::App& app);
void add_recognize(CLI::App& app);
void add_generate(CLI::App& app);


}  // namespace cslens::cli
