// world.h5 / eval.h5 (cslens-dataset): cslens::read_dataset.
#include "core/dataset.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cslens::fuzz::as_file(data, size, ".h5");
  return cslens::fuzz::refused_or_read([&] { cslens::read_dataset(path); });
}
