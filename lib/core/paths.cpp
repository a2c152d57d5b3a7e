#include "core/paths.hpp"

#include <filesystem>
#include <functional>
#include <vector>

namespace cslens {
namespace {

namespace fs = std::filesystem;
constexpr const char* kJoin = " + ";

// f applied to each " + "-separated part of value, joined again.
std::string each_part(const std::string& value, const std::function<std::string(const std::string&)>& f) {
  std::string out;
  size_t from = 0;
  while (true) {
    const size_t at = value.find(kJoin, from);
    const std::string part = value.substr(from, at == std::string::npos ? std::string::npos : at - from);
    out += (from == 0 ? "" : kJoin) + (part.empty() ? part : f(part));
    if (at == std::string::npos) return out;
    from = at + std::char_traits<char>::length(kJoin);
  }
}

fs::path folder_of(const std::string& file) { return fs::absolute(file).lexically_normal().parent_path(); }

}  // namespace

std::string recorded_path(const std::string& source, const std::string& recorder) {
  return each_part(source, [&](const std::string& s) {
    const fs::path abs = fs::absolute(s).lexically_normal();
    const fs::path rel = abs.lexically_relative(folder_of(recorder));
    const bool inside = !rel.empty() && *rel.begin() != "..";
    return inside ? rel.generic_string() : abs.generic_string();
  });
}

std::string resolve_recorded_path(const std::string& recorded, const std::string& recorder) {
  return each_part(recorded, [&](const std::string& r) {
    std::error_code ec;
    const fs::path p(r), folder = fs::path(recorder).parent_path();
    // The recorder may be a link to a file in another folder: its sources are beside the target.
    const fs::path target = fs::weakly_canonical(recorder, ec), target_folder = ec ? folder : target.parent_path();
    const fs::path own = p.is_absolute() ? p : (folder / p).lexically_normal();
    std::vector<fs::path> candidates = {own};
    if (!p.is_absolute()) candidates.push_back((target_folder / p).lexically_normal());  // through a link
    if (!p.is_absolute()) candidates.push_back(p);  // older files: from the writer's working directory
    candidates.push_back(folder / p.filename());    // moved with the recorder
    candidates.push_back(target_folder / p.filename());
    for (const fs::path& c : candidates)
      if (fs::is_regular_file(c, ec)) return c == p ? r : c.string();
    return own.string();
  });
}

}  // namespace cslens
