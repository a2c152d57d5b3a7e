// Atomic output: write to a temporary file beside the target, rename on commit.
// - An exception before commit() (a failed write, a full disk, a kill) leaves the target untouched
//   and removes the temporary.
// - commit() flushes the temporary to the disk (fsync), renames it over the target and fsyncs the
//   folder, so that after it returns a power loss keeps either the old or the new file.
// - Only one process writes a target at a time: a second writer of the same path (another live
//   cslens process) is refused with that process's PID (flock on "<target>.lock").
// - A temporary "<target>.tmp-<pid>" left by a process that is no longer alive is removed by the
//   next writer of that target.
#pragma once
#include <string>

namespace cslens {

class AtomicFile {
 public:
  explicit AtomicFile(std::string target);  // temp path = target + ".tmp-<pid>"; throws naming the target
  ~AtomicFile();                            // removes the temporary unless committed, releases the lock
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& target_path() const { return target_; }
  // fsync(temp), rename(temp, target), fsync(folder); throws std::runtime_error naming the paths
  // and the cause (e.g. "No space left on device").
  void commit();

 private:
  std::string target_;
  std::string temp_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

// The target of a temporary "<target>.tmp-<pid>" (for messages from code that only sees the file
// being written); any other path unchanged.
std::string target_of(const std::string& path);

// Creates the parent directory of `path` if it is missing (no-op for a bare file name).
void ensure_parent_dir(const std::string& path);

}  // namespace cslens
