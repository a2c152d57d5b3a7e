#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace cslens {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTempInfix = ".tmp-";  // "<target>.tmp-<pid>"

std::string cause() { return std::strerror(errno); }

void fsync_path(const std::string& path, bool directory, const std::string& what) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open " + path + " to flush " + what + ": " + cause());
  const int rc = ::fsync(fd);
  const std::string why = rc ? cause() : "";
  ::close(fd);
  // A folder that cannot be fsynced (some file systems refuse it) still holds the renamed file.
  if (rc && !(directory && (errno == EINVAL || errno == EBADF)))
    throw std::runtime_error("cannot flush " + what + " " + path + " to the disk: " + why);
}

// Temporaries "<target>.tmp-<pid>" of processes that are gone.
void remove_stale_temporaries(const std::string& target) {
  const fs::path t(target);
  const fs::path dir = t.parent_path().empty() ? fs::path(".") : t.parent_path();
  const std::string prefix = t.filename().string() + kTempInfix;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (!end || *end || pid <= 0 || pid == long(::getpid())) continue;
    if (::kill(pid_t(pid), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

}  // namespace

AtomicFile::AtomicFile(std::string target) : target_(std::move(target)) {
  if (target_.empty()) throw std::invalid_argument("output path is empty");
  ensure_parent_dir(target_);
  if (fs::is_directory(target_)) throw std::runtime_error("cannot write " + target_ + ": it is a directory");
  const std::string lock = target_ + ".lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw std::runtime_error("cannot write " + target_ + ": " + cause());
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid[32] = {0};
    const ssize_t n = ::pread(lock_fd_, pid, sizeof pid - 1, 0);
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw std::runtime_error("cannot write " + target_ + ": another process (PID " +
                             (n > 0 ? std::string(pid, size_t(n)) : std::string("unknown")) +
                             ") is writing it; wait for it to finish or give another output");
  }
  const std::string me = std::to_string(::getpid());
  // Best effort: without the PID the lock still holds; only a refused writer's message lacks it.
  if (::ftruncate(lock_fd_, 0) == 0) (void)::pwrite(lock_fd_, me.data(), me.size(), 0);
  remove_stale_temporaries(target_);
  temp_ = target_ + kTempInfix + me;
}

AtomicFile::~AtomicFile() {
  if (!committed_) std::remove(temp_.c_str());
  if (lock_fd_ >= 0) {
    // Unlinking first: a writer waiting on this lock file then makes its own.
    std::remove((target_ + ".lock").c_str());
    ::flock(lock_fd_, LOCK_UN);
    ::close(lock_fd_);
  }
}

void AtomicFile::commit() {
  fsync_path(temp_, false, "the new file for");
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw std::runtime_error("cannot rename " + temp_ + " to " + target_ + ": " + ec.message());
  committed_ = true;
  const fs::path parent = fs::path(target_).parent_path();
  fsync_path(parent.empty() ? "." : parent.string(), true, "the folder of");
}

std::string target_of(const std::string& path) {
  const size_t at = path.rfind(kTempInfix);
  if (at == std::string::npos) return path;
  const std::string pid = path.substr(at + std::strlen(kTempInfix));
  if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) return path;
  return path.substr(0, at);
}

void ensure_parent_dir(const std::string& path) {
  auto parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create directory " + parent.string() + ": " + ec.message());
}

}  // namespace cslens
