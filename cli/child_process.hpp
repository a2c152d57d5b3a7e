// Running this same executable as a child process (the stages of reproduce, the seeds of sweep).
#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

#include "core/run_layout.hpp"

namespace cslens::cli {

// Starts `cslens args...`; stdout (and, when `both`, stderr) go to `stdout_to` when it is not empty,
// and stderr (and stdout, if not going to `stdout_to`) to the open file `log_fd` when it is not -1.
pid_t start_child(const std::vector<std::string>& args, const std::string& stdout_to, bool both = false,
                  int log_fd = -1);
// An open, already unlinked temporary file for a child's output (gone with the last descriptor,
// also when the process is killed); -1 when none can be made.
int anonymous_log();
// Everything written to `fd` from its start, to stdout; closes `fd`.
void print_and_close(int fd);
// Waits for a child; returns its exit status (128 when it did not exit normally).
int wait_child(pid_t pid);
int run_child(const std::vector<std::string>& args, const std::string& stdout_to);
// The command line as a user would type it: cslens::command_line (core/run_layout.hpp).
using cslens::command_line;

}  // namespace cslens::cli
