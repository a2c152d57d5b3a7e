// Running the cslens program from a test: its exit code (-1 when a signal ended it) and its
// interleaved standard output and error; reading a file whole.
#pragma once
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace cli_test {

struct Result {
  int code;  // exit code; -1 when the child ended by a signal
  std::string out;
};

inline Result run(const std::string& cmd) {
  Result r{0, ""};
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// `cmd` with files capped at `kb` KiB, as on a full disk: SIGXFSZ ignored, so writes fail with EFBIG.
inline std::string capped(const std::string& cmd, long kb) {
  return "bash -c \"ulimit -f " + std::to_string(kb) + "; trap '' XFSZ; exec " + cmd + "\"";
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace cli_test
