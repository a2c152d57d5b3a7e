// features.h5 (cslens-features): the CAE's reader and the MTRNN's training-data reader.
#include "fuzz_input.hpp"
#include "mtrnn/training_data.hpp"
#include "nn/features.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cslens::fuzz::as_file(data, size, ".h5");
  cslens::fuzz::refused_or_read([&] { cslens::nn::read_features(path); });
  cslens::fuzz::refused_or_read([&] { cslens::nn::read_bounds(path); });
  return cslens::fuzz::refused_or_read([&] { cslens::mtrnn::read_training_data(path); });
}
