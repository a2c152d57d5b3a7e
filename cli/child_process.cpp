#include "child_process.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace cslens::cli {

int anonymous_log() {
  const std::string dir = std::filesystem::temp_directory_path().string();
  int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) return fd;
  std::string name = dir + "/cslens-log-XXXXXX";  // a file system without O_TMPFILE
  fd = mkostemp(name.data(), O_CLOEXEC);
  if (fd >= 0) ::unlink(name.c_str());
  return fd;
}

void print_and_close(int fd) {
  if (fd < 0) return;
  std::fflush(stdout);
  char buf[4096];
  ssize_t n;
  ::lseek(fd, 0, SEEK_SET);
  while ((n = ::read(fd, buf, sizeof buf)) > 0) std::fwrite(buf, 1, size_t(n), stdout);
  ::close(fd);
  std::fflush(stdout);
}

pid_t start_child(const std::vector<std::string>& args, const std::string& stdout_to, bool both, int log_fd) {
  std::fflush(stdout);
  std::fflush(stderr);
  pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start a child process");
  if (pid == 0) {
    if (log_fd >= 0) {
      dup2(log_fd, 2);
      if (stdout_to.empty()) dup2(log_fd, 1);
    }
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
