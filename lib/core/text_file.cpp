#include "core/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace cslens {

void write_text_file(const std::string& path, const std::string& text) {
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    errno = 0;
    std::ofstream f(af.temp_path(), std::ios::binary);
    f << text;
    f.close();  // the last buffered bytes are written here: a full disk shows as a failed close
    if (f.fail())
      throw std::runtime_error("cannot write " + path + (errno ? std::string(": ") + std::strerror(errno) : std::string()) +
                               " (the previous file, if any, is kept)");
  }
  af.commit();
}

std::string base64(const unsigned char* d, size_t n) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (size_t i = 0; i < n; i += 3) {
    const unsigned v = unsigned(d[i]) << 16 | (i + 1 < n ? unsigned(d[i + 1]) << 8 : 0u) | (i + 2 < n ? d[i + 2] : 0u);
    out += abc[v >> 18 & 63];
    out += abc[v >> 12 & 63];
    out += i + 1 < n ? abc[v >> 6 & 63] : '=';
    out += i + 2 < n ? abc[v & 63] : '=';
  }
  return out;
}

}  // namespace cslens
