#include "render/frame_grid.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "render/text.hpp"

namespace cslens::render {
namespace {
std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}
}  // namespace

cv::Mat frame_grid(const std::vector<GridRow>& rows, const GridStyle& st, GridGeometry* geo) {
  if (rows.empty()) throw std::invalid_argument("frame_grid: no rows");
  int fw = 0, fh = 0;
  size_t cols = st.column_titles.size();
  bool captions = false;
  for (auto& r : rows) {
    cols = std::max(cols, r.cells.size());
    for (auto& c : r.cells) {
      captions |= !c.caption.empty();
      if (c.image.empty()) continue;
      if (c.image.type() != CV_8UC3) throw std::invalid_argument("frame_grid: frames must be 8-bit BGR");
      if (fw == 0) fw = c.image.cols, fh = c.image.rows;
      if (c.image.cols != fw || c.image.rows != fh)
        throw std::invalid_argument("frame_grid: frames differ in size (" + std::to_string(fw) + "x" +
                                    std::to_string(fh) + " and " + std::to_string(c.image.cols) + "x" +
                                    std::to_string(c.image.rows) + ")");
    }
  }
  if (fw == 0) throw std::invalid_argument("frame_grid: no frames");
  const double tp = st.text_px;
  const int b = st.border_px, gap = st.gap_px;
  double label_w = 0;
  for (auto& r : rows)
    for (auto& l : lines_of(r.label)) label_w = std::max(label_w, text_width(l, tp));
  const int lw = label_w > 0 ? int(label_w + 2.0 * tp) : gap;
  const int title_h = st.title.empty() ? 0 : int(2.0 * tp);
  const int coltitle_h = st.column_titles.empty() ? 0 : int(1.7 * tp);
  const int cap_h = captions ? int(1.5 * tp) : 0;
  const int cell_w = fw + 2 * b + gap, cell_h = fh + 2 * b + cap_h + gap;
  const int foot_h = st.footnotes.empty() ? 0 : int((1.5 * st.footnotes.size() + 0.5) * tp);
  int W = std::max(lw + int(cols) * cell_w + gap, int(text_width(st.title, 1.15 * tp) + 2 * gap));
  for (auto& f : st.footnotes) W = std::max(W, int(text_width(f, 0.9 * tp) + 2 * gap));
  const int H = gap + title_h + coltitle_h + int(rows.size()) * cell_h + foot_h;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<TextItem> text;
  if (!st.title.empty()) text.push_back({st.title, W / 2.0, gap + 0.8 * tp, 1.15 * tp, 0.5});
  const int y0 = gap + title_h + coltitle_h;
  for (size_t c = 0; c < st.column_titles.size(); ++c)
    text.push_back({st.column_titles[c], lw + c * cell_w + b + fw / 2.0, y0 - 0.75 * tp, tp, 0.5});
  if (geo) geo->cells.assign(rows.size(), {});
  for (size_t r = 0; r < rows.size(); ++r) {
    const int y = y0 + int(r) * cell_h;
    auto ls = lines_of(rows[r].label);
    for (size_t i = 0; i < ls.size(); ++i)
      text.push_back({ls[i], 0.5 * tp, y + b + fh / 2.0 + (double(i) - (ls.size() - 1) / 2.0) * 1.6 * tp, tp, 0});
    for (size_t c = 0; c < rows[r].cells.size(); ++c) {
      const GridCell& cell = rows[r].cells[c];
      const int x = lw + int(c) * cell_w;
      const cv::Rect frame(x + b, y + b, fw, fh);
      if (geo) geo->cells[r].push_back(cell.image.empty() ? cv::Rect() : frame);
      if (cell.image.empty()) continue;
      if (cell.bordered)
        cv::rectangle(img, cv::Rect(x, y, fw + 2 * b, fh + 2 * b), cv::Scalar(cell.border.b, cell.border.g, cell.border.r),
                      cv::FILLED);
      cell.image.copyTo(img(frame));
      if (!cell.caption.empty()) text.push_back({cell.caption, x + b + fw / 2.0, y + fh + 2 * b + 0.75 * tp, 0.85 * tp, 0.5});
    }
  }
  for (size_t i = 0; i < st.footnotes.size(); ++i)
    text.push_back({st.footnotes[i], double(gap), y0 + rows.size() * cell_h + (1.5 * i + 0.6) * tp, 0.9 * tp, 0});
  draw_text(img, text);
  return img;
}

}  // namespace cslens::render
