// CSV / TSV text: points (load_points) and labels (load_label_table), as both extensions.
#include "analysis/io.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (const char* ext : {".csv", ".tsv"}) {
    const std::string path = cslens::fuzz::as_file(data, size, ext);
    cslens::fuzz::refused_or_read([&] { cslens::analysis::load_points(path); });
    cslens::fuzz::refused_or_read([&] { cslens::analysis::load_label_table(path); });
  }
  return 0;
}
