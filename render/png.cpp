#include "render/png.hpp"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace cslens::render {

std::vector<uint8_t> encode_png(const cv::Mat& img) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(img.cols);
  image.height = png_uint_32(img.rows);
  image.flags = PNG_IMAGE_FLAG_FAST;  // fast filters and compression, as OpenCV's default (level 1)
  if (img.empty()) throw std::invalid_argument("encode_png: empty image");
  switch (img.type()) {
    case CV_8UC1: image.format = PNG_FORMAT_GRAY; break;
    case CV_8UC3: image.format = PNG_FORMAT_BGR; break;
    case CV_8UC4: image.format = PNG_FORMAT_BGRA; break;
    default:
      throw std::invalid_argument("encode_png: image of OpenCV type " + std::to_string(img.type()) + " (" +
                                  std::to_string(img.channels()) + " channels); need 8-bit grey, BGR or BGRA");
  }
  const cv::Mat m = img.isContinuous() ? img : img.clone();
  const png_int_32 stride = png_int_32(m.step[0]);  // bytes per row, in components of 8 bits
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, m.data, stride, nullptr))
    throw std::runtime_error(std::string("cannot encode PNG: ") + image.message);
  std::vector<uint8_t> out(size);
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, m.data, stride, nullptr))
    throw std::runtime_error(std::string("cannot encode PNG: ") + image.message);
  out.resize(size);
  return out;
}

void write_png(const std::string& path, const cv::Mat& img) {
  const std::vector<uint8_t> buf = encode_png(img);
  AtomicFile af(path);
  std::FILE* f = std::fopen(af.temp_path().c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path);
  const size_t n = std::fwrite(buf.data(), 1, buf.size(), f);
  const bool closed = std::fclose(f) == 0;
  if (n != buf.size() || !closed) throw std::runtime_error("cannot write " + path + " (disk full or not writable)");
  af.commit();
}

}  // namespace cslens::render
