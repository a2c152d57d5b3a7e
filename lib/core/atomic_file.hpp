// Atomic output: write to a temporary file beside the target, rename on commit.
// A crash or an exception before commit() leaves the target untouched and removes the temporary.
#pragma once
#include <string>

namespace cslens {

class AtomicFile {
 public:
  explicit AtomicFile(std::string target);  // temp path = target + ".tmp-<pid>"
  ~AtomicFile();                            // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  const std::string& temp_path() const { return temp_; }
  const std::string& target_path() const { return target_; }
  void commit();  // rename(temp, target); throws std::runtime_error naming both paths on failure

 private:
  std::string target_;
  std::string temp_;
  bool committed_ = false;
};

// Creates the parent directory of `path` if it is missing (no-op for a bare file name).
void ensure_parent_dir(const std::string& path);

}  // namespace cslens
