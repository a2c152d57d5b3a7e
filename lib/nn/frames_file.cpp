#include "nn/frames_file.hpp"

#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "core/paths.hpp"

namespace cslens::nn {

void write_frames(const std::string& path, const FramesFile& fr) {
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    H5::H5File h = h5::create(af.temp_path());
    h5::write_format(h, kFramesFormat, kFramesVersion);
    h5::set_attr(h, "cae", recorded_path(fr.cae, path));
    h5::set_attr(h, "source", recorded_path(fr.source, path));
    h5::write(h, "images", fr.images.data(),
              {hsize_t(fr.N), hsize_t(fr.T), hsize_t(fr.H), hsize_t(fr.W), hsize_t(fr.C)}, 1);
    h5::close(h, af.target_path());  // surfaces write errors before the rename
  }
  af.commit();
}

FramesFile read_frames(const std::string& path) {
  H5::H5File h = h5::open_read(path);
  h5::check_format(h, path, kFramesFormat, kFramesVersion);
  FramesFile fr;
  h5::Shape s;
  fr.images = h5::read<uint8_t>(h, "images", &s);
  if (s.size() != 5 || s[0] < 1 || s[1] < 1)
    throw std::runtime_error(path + ": /images has shape " + h5::shape_str(s) + ", expected [N, T, H, W, C]");
  fr.N = int(s[0]), fr.T = int(s[1]), fr.H = int(s[2]), fr.W = int(s[3]), fr.C = int(s[4]);
  if (h5::has_attr(h, "cae")) fr.cae = resolve_recorded_path(h5::attr_string(h, "cae"), path);
  if (h5::has_attr(h, "source")) fr.source = resolve_recorded_path(h5::attr_string(h, "source"), path);
  return fr;
}

}  // namespace cslens::nn
