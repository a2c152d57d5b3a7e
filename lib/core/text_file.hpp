// Writing a text file atomically with its stream checked: a failed write throws naming the file and
// leaves any previous file in place.
#pragma once
#include <string>

namespace cslens {

void write_text_file(const std::string& path, const std::string& text);

// RFC 4648 base64 of `n` bytes (for images inlined in notebooks and pages).
std::string base64(const unsigned char* data, size_t n);

}  // namespace cslens
