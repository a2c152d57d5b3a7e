// Option groups that several commands share, declared once so that their names, help and
// defaults agree.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "nn/winograd.hpp"

namespace cslens::cli {

// --conv auto|winograd|im2col: the CAE convolutions' kernels (default: CSLENS_NN_CONV, else auto).
// The value is checked when the command runs: conv_algorithm(*value).
void add_conv_option(CLI::App* c, std::string* value);
nn::ConvAlgorithm conv_algorithm(const std::string& value);

// --components LIST and --sign RULE: which principal components (numbered from 1) the command
// works in, and the PCA sign rule (component, as scikit-learn >= 1.5; or legacy). `use` says what
// the command does with them ("cluster in", "report", ...).
void add_pca_options(CLI::App* c, std::string* components, std::string* sign, const std::string& use);

// An input file option `name` whose older spelling `old` stays accepted, hidden from the help, for
// one version (CHANGELOG.md). A required input says "(required)" in its help and is checked with
// require_input when the command runs, so that either spelling satisfies it.
void add_input(CLI::App* c, const std::string& name, const std::string& old, std::string* value, const std::string& help,
               bool required);
void require_input(const std::string& value, const std::string& name);  // throws "NAME is required"

}  // namespace cslens::cli
