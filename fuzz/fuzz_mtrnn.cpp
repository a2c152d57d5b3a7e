// model.h5 (the MTRNN checkpoint): cslens::mtrnn::load_checkpoint and the analysis' view of it.
#include "analysis/io.hpp"
#include "fuzz_input.hpp"
#include "mtrnn/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cslens::fuzz::as_file(data, size, ".h5");
  cslens::fuzz::refused_or_read([&] { cslens::mtrnn::load_checkpoint(path); });
  return cslens::fuzz::refused_or_read([&] { cslens::analysis::load_model(path); });
}
