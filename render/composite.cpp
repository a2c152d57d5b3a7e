#include "render/composite.hpp"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace cslens::render {

cv::Mat to_bgr(const uint8_t* rgb, int width, int height, int scale) {
  cv::Mat m(height, width, CV_8UC3, const_cast<uint8_t*>(rgb));
  cv::Mat bgr;
  cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  if (scale > 1) cv::resize(bgr, bgr, cv::Size(width * scale, height * scale), 0, 0, cv::INTER_NEAREST);
  return bgr;
}

cv::Mat contact_sheet(const std::vector<SheetRow>& rows, const std::vector<std::string>& titles, int label_width,
                      int gap) {
  if (rows.empty() || rows[0].frames.empty()) throw std::invalid_argument("contact_sheet: no frames");
  const int fw = rows[0].frames[0].cols, fh = rows[0].frames[0].rows;
  size_t cols = 0;
  for (auto& r : rows) cols = std::max(cols, r.frames.size());
  const int title_h = titles.empty() ? gap : 24;
  cv::Mat sheet(title_h + int(rows.size()) * (fh + gap), label_width + int(cols) * (fw + gap), CV_8UC3,
                cv::Scalar(255, 255, 255));
  for (size_t c = 0; c < titles.size() && c < cols; ++c)
    cv::putText(sheet, titles[c], cv::Point(label_width + int(c) * (fw + gap) + 2, 17), cv::FONT_HERSHEY_SIMPLEX,
                0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  for (size_t r = 0; r < rows.size(); ++r) {
    const int y = title_h + int(r) * (fh + gap);
    cv::putText(sheet, rows[r].label, cv::Point(4, y + fh / 2 + 5), cv::FONT_HERSHEY_SIMPLEX, 0.42,
                cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    for (size_t c = 0; c < rows[r].frames.size(); ++c) {
      const cv::Mat& f = rows[r].frames[c];
      if (f.cols != fw || f.rows != fh || f.type() != CV_8UC3)
        throw std::invalid_argument("contact_sheet: frames differ in size or type");
      f.copyTo(sheet(cv::Rect(label_width + int(c) * (fw + gap), y, fw, fh)));
    }
  }
  return sheet;
}

void frame_border(cv::Mat& img, const cv::Scalar& bgr, int t) {
  cv::rectangle(img, cv::Rect(t / 2, t / 2, img.cols - t, img.rows - t), bgr, t);
}

}  // namespace cslens::render
