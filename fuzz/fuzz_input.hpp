// What every fuzz target shares: the fuzzer's bytes as a file that the reader under test opens by
// path, as a user's file would be. A reader may refuse the bytes with std::exception (a message
// for the user); anything else that escapes (HDF5's own exceptions, a crash, a sanitizer report,
// an allocation beyond libFuzzer's limit) is a finding.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <new>
#include <string>

namespace cslens::fuzz {

// A private file in /dev/shm (memory, not disk) holding `data`; rewritten on every call.
inline std::string as_file(const uint8_t* data, size_t size, const char* extension) {
  const std::string path = "/dev/shm/cslens-fuzz-" + std::to_string(getpid()) + extension;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) std::abort();
  return path;
}

// Runs a reader; the toolkit's refusals are expected outcomes, not findings. A failed allocation
// is a finding: a reader refuses a size its file cannot hold before it allocates, so an allocation
// beyond the memory limit (libFuzzer's -malloc_limit_mb, the regression test's ulimit -v) means a
// size was trusted.
template <class F>
int refused_or_read(F&& read) {
  try {
    read();
  } catch (const std::bad_alloc&) {
    std::fputs("fuzz: an allocation failed: the reader trusted a size from the file\n", stderr);
    std::abort();
  } catch (const std::exception&) {
  }
  return 0;
}

}  // namespace cslens::fuzz
