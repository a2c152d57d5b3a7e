#include "core/paths.hpp"

#include <filesystem>
#include <functional>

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
    const fs::path p(r);
    if (p.is_absolute()) return r;
    const fs::path own = (fs::path(recorder).parent_path() / p).lexically_normal();
    if (fs::is_regular_file(own, ec)) return own.string();
    if (fs::is_regular_file(p, ec)) return r;
    const fs::path beside = fs::path(recorder).parent_path() / p.filename();
    if (fs::is_regular_file(beside, ec)) return beside.string();
    return own.string();
  });
}

}  // namespace cslens
