// Writing a text file atomically with its stream checked: a failed write throws naming the file and
// leaves any previous file in place.
#pragma once
#include <string>

namespace cslens::cli {

void write_text_file(const std::string& path, const std::string& text);

}  // namespace cslens::cli
