#include "options.hpp"

#include <cstdlib>

namespace cslens::cli {

void add_conv_option(CLI::App* c, std::string* value) {
  const char* env = std::getenv("CSLENS_NN_CONV");
  *value = env && *env ? env : "auto";
  c->add_option("--conv", *value,
                "CAE convolutions: auto (Winograd where it fits) or im2col (the reference path); "
                "default: $CSLENS_NN_CONV, else auto")
      ->capture_default_str();
}

void add_pca_options(CLI::App* c, std::string* components, std::string* sign, const std::string& use) {
  c->add_option("--components", *components, use + " these principal components, numbered from 1, e.g. 1,4,6 (default: all)");
  c->add_option("--sign", *sign, "PCA sign rule: component (scikit-learn >= 1.5) or legacy (< 1.5)")->capture_default_str();
}

void add_input(CLI::App* c, const std::string& name, const std::string& old, std::string* value, const std::string& help,
               bool required) {
  c->add_option(name, *value, help + (required ? " (required)" : ""));
  c->add_option(old, *value, "the old name of " + name)->group("");
}

void require_input(const std::string& value, const std::string& name) {
  if (value.empty()) throw std::invalid_argument(name + " is required");
}

nn::ConvAlgorithm conv_algorithm(const std::string& value) {
  try {
    return nn::parse_conv_algorithm(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--conv: ") + e.what());
  }
}

}  // namespace cslens::cli
