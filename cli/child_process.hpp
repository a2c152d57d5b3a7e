// Running this same executable as a child process (the stages of reproduce, the seeds of sweep).
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

#include "core/run_layout.hpp"

namespace cslens::cli {

// Starts `cslens args...`; stdout (and, when `both`, stderr) go to `stdout_to` when it is not empty.
pid_t start_child(const std::vector<std::string>& args, const std::string& stdout_to, bool both = false);
// Waits for a child; returns its exit status (128 when it did not exit normally).
int wait_child(pid_t pid);
int run_child(const std::vector<std::string>& args, const std::string& stdout_to);
// The command line as a user would type it: cslens::command_line (core/run_layout.hpp).
using cslens::command_line;

}  // namespace cslens::cli
