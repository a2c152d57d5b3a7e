#include "text_output.hpp"

#include <fstream>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace cslens::cli {

void write_text_file(const std::string& path, const std::string& text) {
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    std::ofstream f(af.temp_path(), std::ios::binary);
    f << text;
    f.flush();
    if (!f) throw std::runtime_error("cannot write " + path);
  }
  af.commit();
}

}  // namespace cslens::cli
