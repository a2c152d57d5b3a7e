// .npy points: cslens::npy::read.
#include "core/npy.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = cslens::fuzz::as_file(data, size, ".npy");
  return cslens::fuzz::refused_or_read([&] { cslens::npy::read(path); });
}
