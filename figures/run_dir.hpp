// A run directory (see notes on the run layout in README.md, "Figures"): which stage wrote which
// file, and what to tell a user whose run lacks one.
#pragma once
#include <stdexcept>
#include <string>

#include "core/run_layout.hpp"

namespace cslens::figures {

// A stage's output is missing; what() names the file and the command that makes it.
class MissingInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunDir {
 public:
  explicit RunDir(std::string dir);  // throws std::invalid_argument when dir is not a directory
  const std::string& dir() const { return dir_; }
  std::string path(const std::string& file) const;  // dir/file
  bool has(const std::string& file) const;
  // Returns path(file); throws MissingInput "<dir>/<file> is missing; make it with: <command>".
  std::string require(const std::string& file) const;

 private:
  std::string dir_;
};

// command_for(file, dir): the command that writes a file of a run (core/run_layout.hpp).
using cslens::command_for;

}  // namespace cslens::figures
