// The fuzz targets outside libFuzzer: feeds each file named on the command line to the target's
// LLVMFuzzerTestOneInput once, in the ordinary build. The found inputs of tests/data/fuzz/ run
// through it in test_fuzz_regressions: a reader may refuse a file with the toolkit's error (the
// target catches it); an HDF5 exception escaping a reader ends here in std::terminate, a failure.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    std::ifstream in(argv[i], std::ios::binary);
    if (!in) {
      std::fprintf(stderr, "replay: cannot read %s\n", argv[i]);
      return 2;
    }
    const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  return 0;  // the targets' private copies of the input (fuzz_input.hpp) go with the process
}
