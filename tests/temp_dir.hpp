// One temporary folder per test process and name, /tmp/cslens-<name>-<pid>: made on first use and
// removed with everything in it when the process exits (ctest runs every test in a process of its
// own, so a folder left behind per test would fill /tmp over a few hundred runs).
#pragma once
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <system_error>

namespace cslens_test {

inline std::filesystem::path process_temp_dir(const std::string& name) {
  struct RemovedAtExit {
    std::filesystem::path dir;
    ~RemovedAtExit() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  };
  static std::map<std::string, RemovedAtExit> dirs;
  RemovedAtExit& d = dirs[name];
  if (d.dir.empty()) d.dir = std::filesystem::temp_directory_path() / ("cslens-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(d.dir);
  return d.dir;
}

}  // namespace cslens_test
