// Compositing frames into figures with OpenCV: nearest-neighbour upscaling (pixels stay honest),
// labelled contact sheets, coloured frames; writing them as PNG: render/png.hpp (included here).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "render/png.hpp"

namespace cslens::render {

// Wraps an RGB (H, W, 3) buffer as a BGR cv::Mat copy, upscaled by `scale` (nearest neighbour).
cv::Mat to_bgr(const uint8_t* rgb, int width, int height, int scale = 1);

struct SheetRow {
  std::string label;            // drawn left of the row
  std::vector<cv::Mat> frames;  // BGR, all the same size
};

// Rows of frames with a label column on the left and optional column titles on top.
cv::Mat contact_sheet(const std::vector<SheetRow>& rows, const std::vector<std::string>& column_titles,
                      int label_width = 260, int gap = 4);

// Draws a `thickness`-pixel border of colour `bgr` inside the image.
void frame_border(cv::Mat& img, const cv::Scalar& bgr, int thickness = 3);

}  // namespace cslens::render
