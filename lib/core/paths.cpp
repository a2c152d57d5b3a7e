#include "core/paths.hpp"

#include <filesystem>

namespace cslens {

std::string resolve_recorded_path(const std::string& recorded, const std::string& recorder) {
  namespace fs = std::filesystem;
  if (recorded.empty()) return "";
  std::error_code ec;
  if (fs::is_regular_file(recorded, ec)) return recorded;
  const fs::path beside = fs::path(recorder).parent_path() / fs::path(recorded).filename();
  if (fs::is_regular_file(beside, ec)) return beside.string();
  return "";
}

}  // namespace cslens
