// cae.h5 (the CAE checkpoint): cslens::nn::load_checkpoint.
#include "fuzz_input.hpp"
#include "nn/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cslens::fuzz::as_file(data, size, ".h5");
  return cslens::fuzz::refused_or_read([&] { cslens::nn::load_checkpoint(path); });
}
