// generated.h5 (cslens-generation): its reader, and the figures' frame reader of any frames file.
#include "figures/inputs.hpp"
#include "fuzz_input.hpp"
#include "mtrnn/results_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cslens::fuzz::as_file(data, size, ".h5");
  cslens::fuzz::refused_or_read([&] { cslens::mtrnn::read_generated(path); });
  return cslens::fuzz::refused_or_read([&] { cslens::figures::load_frames(path + ":0"); });
}
