#include "child_process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace cslens::cli {

pid_t start_child(const std::vector<std::string>& args, const std::string& stdout_to, bool both) {
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start a child process");
  if (pid == 0) {
    if (!stdout_to.empty()) {
      int fd = ::open(stdout_to.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        if (both) dup2(fd, 2);
        close(fd);
      }
    }
    setenv("CSLENS_SINGLE_PROCESS", "1", 1);  // a child of an MPI rank is a process of its own, not a rank
    std::vector<char*> argv;
    std::string self = "/proc/self/exe";
    argv.push_back(const_cast<char*>("cslens"));
    for (auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(self.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int wait_child(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

int run_child(const std::vector<std::string>& args, const std::string& stdout_to) {
  return wait_child(start_child(args, stdout_to));
}


}  // namespace cslens::cli
