// recognized.h5 (cslens-recognition): the verdict's and the analysis' readers.
#include "analysis/io.hpp"
#include "fuzz_input.hpp"
#include "mtrnn/results_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cslens::fuzz::as_file(data, size, ".h5");
  cslens::fuzz::refused_or_read([&] { cslens::mtrnn::read_recognized(path); });
  return cslens::fuzz::refused_or_read([&] { cslens::analysis::load_recognized(path); });
}
