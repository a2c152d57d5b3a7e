// The fuzz targets outside libFuzzer: feeds each file named on the command line to the target's
// LLVMFuzzerTestOneInput once, in the ordinary build. The found inputs of tests/data/fuzz/ run
// through it in test_fuzz_regressions: a reader may refuse a file with the toolkit's error (the
// target catches it); an HDF5 exception escaping a reader ends here in std::terminate, a failure.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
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
  // The targets' private copies of the input (fuzz_input.hpp) go with the process.
  const std::string mine = "cslens-fuzz-" + std::to_string(getpid()) + ".";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec))
    if (e.path().filename().string().rfind(mine, 0) == 0) std::filesystem::remove(e.path(), ec);
  return 0;
}
