// What every fuzz target shares: the fuzzer's bytes as a file that the reader under test opens by
// path, as a user's file would be. A reader may refuse the bytes with std::exception (a message
// for the user); anything else that escapes (HDF5's own exceptions, a crash, a sanitizer report,
// an allocation beyond libFuzzer's limit) is a finding.
#pragma once
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

namespace cslens::fuzz {

inline constexpr const char* kFilePrefix = "cslens-fuzz-";  // then the process's id and an extension

// Removes the files in /dev/shm of process `pid_or_ended`, or (when negative) of every process
// that has ended. A fuzzer's finding ends its process without a chance to remove its own, and
// every start of libFuzzer or of a replay is a new process, so each one clears what ended ones
// left.
inline void remove_files_of(long pid_or_ended) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(kFilePrefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + std::char_traits<char>::length(kFilePrefix), nullptr, 10);
    const bool ended = pid > 0 && kill(pid_t(pid), 0) != 0 && errno == ESRCH;
    if (pid_or_ended < 0 ? ended : pid == pid_or_ended) std::filesystem::remove(e.path(), ec);
  }
}

// A private file in /dev/shm (memory, not disk) holding `data`; rewritten on every call, removed
// when the process exits normally (or by the next process, see remove_files_of).
inline std::string as_file(const uint8_t* data, size_t size, const char* extension) {
  static const bool cleared = [] {
    remove_files_of(-1);
    std::atexit([] { remove_files_of(getpid()); });
    return true;
  }();
  (void)cleared;
  const std::string path = std::string("/dev/shm/") + kFilePrefix + std::to_string(getpid()) + extension;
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
