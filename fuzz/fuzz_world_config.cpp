// The world config (JSON): cslens::world::parse_config.
#include <string>

#include "fuzz_input.hpp"
#include "world/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string json(reinterpret_cast<const char*>(data), size);
  return cslens::fuzz::refused_or_read([&] { cslens::world::parse_config(json); });
}
