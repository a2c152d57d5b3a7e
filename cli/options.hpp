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

}  // namespace cslens::cli
