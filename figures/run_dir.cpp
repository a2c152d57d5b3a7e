#include "figures/run_dir.hpp"

#include <filesystem>

namespace cslens::figures {

RunDir::RunDir(std::string dir) : dir_(std::move(dir)) {
  if (!std::filesystem::is_directory(dir_))
    throw std::invalid_argument("run directory " + dir_ + " does not exist (make one with: cslens simulate --out " +
                                dir_ + ")");
}

std::string RunDir::path(const std::string& file) const { return (std::filesystem::path(dir_) / file).string(); }

bool RunDir::has(const std::string& file) const { return std::filesystem::is_regular_file(path(file)); }

std::string RunDir::require(const std::string& file) const {
  if (!has(file)) throw MissingInput(path(file) + " is missing; make it with: " + command_for(file, dir_));
  return path(file);
}

}  // namespace cslens::figures
