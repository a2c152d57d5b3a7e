// PNG files with libpng (its simplified API): the images of every figure, grid and sprite.
// OpenCV's own encoder (opencv_imgcodecs) would do the same, but Debian's build of it pulls in some
// 120 libraries (GDAL, GDCM, codecs) whose loading cost every cslens command about 0.1 s at start.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace cslens::render {

// The PNG bytes of an 8-bit image: CV_8UC1 (grey), CV_8UC3 (BGR, OpenCV's order) or CV_8UC4 (BGRA);
// the pixels stored as they are (8 bits per channel, no gamma conversion). Throws
// std::invalid_argument naming the type for any other image, std::runtime_error if libpng fails.
std::vector<uint8_t> encode_png(const cv::Mat& img);

// Writes encode_png(img) atomically (core/atomic_file); throws std::runtime_error naming the path
// on failure, leaving no file behind.
void write_png(const std::string& path, const cv::Mat& img);

}  // namespace cslens::render
