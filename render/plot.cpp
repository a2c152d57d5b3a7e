// Layout (page in mm, from plgspa): an optional title strip on top, a legend strip on the right or
// at the bottom sized from the longest legend text, and the panels in a rows x cols grid in what
// is left. Each 2-D panel reserves margins (in text heights) for tick labels and axis titles.
#include "render/plot.hpp"

#include <plstream.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace cslens::render {
namespace {

std::string esc(const std::string& s) {  // PLplot's text escape character is '#'
  std::string o;
  for (char c : s) o += (c == '#') ? std::string("##") : std::string(1, c);
  return o;
}

size_t glyphs(const std::string& s) {  // UTF-8 code points
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

const char* device_for(const std::string& path) {
  auto ends = [&](const char* e) {
    std::string x(e);
    return path.size() >= x.size() && path.compare(path.size() - x.size(), x.size(), x) == 0;
  };
  if (ends(".png")) return "pngcairo";
  if (ends(".svg")) return "svgcairo";
  if (ends(".pdf")) return "pdfcairo";
  throw std::invalid_argument("plot: " + path + ": the file name must end in .png, .svg or .pdf");
}

struct LegendEntry {
  std::string label, marker;
  Rgb colour;
  LineStyle line = LineStyle::None;
  bool box = false;  // a colour box (bar segment)
};

class Painter {
 public:
  Painter(plstream& p) : p_(p) {}
  int index(Rgb c) {  // cmap0 slot of a colour (0 = background, 1 = ink)
    auto it = slots_.find(key(c));
    if (it != slots_.end()) return it->second;
    int i = next_++;
    if (i >= 255) return 1;
    p_.scol0(i, c.r, c.g, c.b);
    slots_[key(c)] = i;
    return i;
  }
  void use(Rgb c) { p_.col0(index(c)); }

 private:
  static int key(Rgb c) { return (c.r << 16) | (c.g << 8) | c.b; }
  plstream& p_;
  std::map<int, int> slots_;
  int next_ = 2;
};

void line_style(plstream& p, LineStyle s) { p.lsty(s == LineStyle::Dotted ? 2 : s == LineStyle::Dashed ? 3 : 1); }

void data_range(const std::vector<const std::vector<double>*>& vs, Range given, double& lo, double& hi) {
  if (given.set()) {
    lo = given.lo, hi = given.hi;
    return;
  }
  lo = INFINITY, hi = -INFINITY;
  for (auto* v : vs)
    for (double x : *v)
      if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  double m = 0.05 * (hi - lo);
  lo -= m, hi += m;
}

void validate(const Figure& f) {
  if (f.width < 100 || f.height < 80 || f.width > 20000 || f.height > 20000)
    throw std::invalid_argument("plot: figure size " + std::to_string(f.width) + " x " + std::to_string(f.height) +
                                " outside 100..20000 x 80..20000");
  if (f.panels.empty()) throw std::invalid_argument("plot: the figure has no panels");
  if (f.rows < 1 || f.cols < 1 || int(f.panels.size()) > f.rows * f.cols)
    throw std::invalid_argument("plot: " + std::to_string(f.panels.size()) + " panels do not fit a " +
                                std::to_string(f.rows) + " x " + std::to_string(f.cols) + " grid");
  for (auto& pn : f.panels) {
    for (auto& s : pn.series) {
      if (s.x.size() != s.y.size() || (pn.kind == PanelKind::XYZ && s.z.size() != s.x.size()))
        throw std::invalid_argument("plot: series '" + s.label + "' has " + std::to_string(s.x.size()) + " x, " +
                                    std::to_string(s.y.size()) + " y and " + std::to_string(s.z.size()) +
                                    " z values");
    }
    for (auto& g : pn.bars.segments)
      if (g.values.size() != pn.bars.categories.size())
        throw std::invalid_argument("plot: bar segment '" + g.label + "' has " + std::to_string(g.values.size()) +
                                    " values for " + std::to_string(pn.bars.categories.size()) + " categories");
  }
}

std::vector<LegendEntry> legend_entries(const Figure& f) {
  std::vector<LegendEntry> out;
  auto add = [&](LegendEntry e) {
    if (e.label.empty()) return;
    for (auto& o : out)
      if (o.label == e.label) return;
    out.push_back(std::move(e));
  };
  for (auto& pn : f.panels) {
    for (auto& s : pn.series) add({s.label, s.marker, s.colour, s.line, false});
    for (auto& g : pn.bars.segments) add({g.label, "", g.colour, LineStyle::None, true});
  }
  return out;
}

struct Box { double x0, x1, y0, y1; };

double nice_step(double span) {  // 1, 2 or 5 x 10^k giving 3 to 6 ticks over span
  const double raw = span / 4.0, e = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * e >= raw) return m * e;
  return 10 * e;
}

double luminance(Rgb c) { return (0.299 * c.r + 0.587 * c.g + 0.114 * c.b) / 255.0; }  // normalised page coordinates

void draw_xy(plstream& p, Painter& c, const Panel& pn, double ch_scale) {
  std::vector<const std::vector<double>*> xs, ys;
  for (auto& s : pn.series) xs.push_back(&s.x), ys.push_back(&s.y);
  double x0, x1, y0, y1;
  data_range(xs, pn.x, x0, x1);
  data_range(ys, pn.y, y0, y1);
  p.wind(x0, x1, y0, y1);
  p.sxax(6, 0);
  p.syax(6, 0);
  if (pn.grid) {
    c.use(kGridGrey);
    p.width(0.6);
    p.box("g", 0, 0, "g", 0, 0);
  }
  for (auto& s : pn.series) {
    c.use(s.colour);
    std::vector<PLFLT> x(s.x.begin(), s.x.end()), y(s.y.begin(), s.y.end());
    if (s.line != LineStyle::None && x.size() > 1) {
      line_style(p, s.line);
      p.width(s.line_width);
      p.line(int(x.size()), x.data(), y.data());
      p.lsty(1);
    }
    if (!s.marker.empty() && !x.empty()) {
      p.schr(0, s.marker_scale * ch_scale);
      p.string(int(x.size()), x.data(), y.data(), s.marker.c_str());
      p.schr(0, 1.0);
    }
  }
  p.col0(1);
  p.width(1.0);
  p.box("bcnst", 0, 0, "bcnstv", 0, 0);
}

void draw_xyz(plstream& p, Painter& c, const Panel& pn, double ch_scale) {
  std::vector<const std::vector<double>*> xs, ys, zs;
  for (auto& s : pn.series) xs.push_back(&s.x), ys.push_back(&s.y), zs.push_back(&s.z);
  double x0, x1, y0, y1, z0, z1;
  data_range(xs, pn.x, x0, x1);
  data_range(ys, pn.y, y0, y1);
  data_range(zs, pn.z, z0, z1);
  p.wind(-0.92, 0.92, -0.62, 1.22);
  p.w3d(1.0, 1.0, 1.0, x0, x1, y0, y1, z0, z1, pn.altitude, pn.azimuth);
  p.col0(1);
  p.width(1.0);
  p.sxax(6, 0);
  p.syax(6, 0);
  p.szax(6, 0);  // plain numbers, never "(x10^-1)"
  p.box3("bnstu", esc(pn.xlabel).c_str(), nice_step(x1 - x0), 0, "bnstu", esc(pn.ylabel).c_str(), nice_step(y1 - y0), 0,
         "bnstv", "", nice_step(z1 - z0), 0);
  p.mtex("l", 1.5, 0.62, 0.5, esc(pn.zlabel).c_str());  // box3 drops the z title on some views
  for (auto& s : pn.series) {
    if (s.drop_lines) {
      c.use(kGridGrey);
      p.width(1.0);
      for (size_t i = 0; i < s.x.size(); ++i) {
        PLFLT lx[2] = {s.x[i], s.x[i]}, ly[2] = {s.y[i], s.y[i]}, lz[2] = {s.z[i], z0};
        p.line3(2, lx, ly, lz);
      }
    }
  }
  for (auto& s : pn.series) {
    c.use(s.colour);
    std::vector<PLFLT> x(s.x.begin(), s.x.end()), y(s.y.begin(), s.y.end()), z(s.z.begin(), s.z.end());
    if (s.line != LineStyle::None && x.size() > 1) {
      line_style(p, s.line);
      p.width(s.line_width);
      p.line3(int(x.size()), x.data(), y.data(), z.data());
      p.lsty(1);
    }
    if (!s.marker.empty() && !x.empty()) {
      p.schr(0, s.marker_scale * ch_scale);
      p.string3(int(x.size()), x.data(), y.data(), z.data(), s.marker.c_str());
      p.schr(0, 1.0);
    }
  }
  p.col0(1);
}

void draw_bars(plstream& p, Painter& c, const Panel& pn, double ch_mm, double vp_w_mm, double vp_h_mm) {
  const Bars& b = pn.bars;
  const int K = int(b.categories.size()), G = int(b.segments.size());
  double lo = 0, hi = 0;
  for (int k = 0; k < K; ++k) {
    double sum = 0;
    for (auto& g : b.segments) {
      double v = std::isfinite(g.values[k]) ? g.values[k] : 0;
      if (b.stacked) sum += v;
      else lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (b.stacked) hi = std::max(hi, sum);
  }
  if (pn.y.set()) lo = std::min(pn.y.lo, lo - (lo < 0 ? 0.12 * (hi - lo) : 0)), hi = std::max(pn.y.hi, hi);
  else hi += 0.08 * (hi - lo + 1e-12), lo -= (lo < 0 ? 0.12 * (hi - lo) : 0);
  if (hi - lo < 1e-12) hi = lo + 1;
  const double xa = -0.6, xb = K - 0.4;
  p.wind(xa, xb, lo, hi);
  if (pn.grid) {
    c.use(kGridGrey);
    p.width(0.6);
    p.box("", 0, 0, "g", 0, 0);
  }
  for (int k = 0; k < K; ++k) {
    double base = 0;
    for (int g = 0; g < G; ++g) {
      const bool missing = !std::isfinite(b.segments[g].values[k]);
      double v = missing ? 0 : b.segments[g].values[k];
      double l, r, y0, y1;
      if (b.stacked) l = k - 0.35, r = k + 0.35, y0 = base, y1 = base + v, base = y1;
      else l = k - 0.4 + 0.8 * g / G + 0.04 / G, r = k - 0.4 + 0.8 * (g + 1) / G - 0.04 / G, y0 = 0, y1 = v;
      PLFLT fx[4] = {l, r, r, l}, fy[4] = {y0, y0, y1, y1};
      c.use(b.segments[g].colour);
      p.fill(4, fx, fy);
      p.col0(1);
      p.width(0.8);
      PLFLT ox[5] = {l, r, r, l, l}, oy[5] = {y0, y0, y1, y1, y0};
      p.line(5, ox, oy);
      if (b.value_labels && b.stacked) {
        // The segment's label inside it: across when it fits the bar, along it when it fits the
        // segment's height, else none (the legend still names it). Dark segments get white text.
        const std::string& raw = b.segments[g].inner_label.empty() ? b.segments[g].label : b.segments[g].inner_label;
        const std::string t = esc(raw);
        const double len_mm = 0.62 * 0.75 * ch_mm * double(glyphs(raw));
        const double bar_mm = (r - l) / (xb - xa) * vp_w_mm, seg_mm = (y1 - y0) / (hi - lo) * vp_h_mm;
        p.schr(0, 0.75);
        if (luminance(b.segments[g].colour) < 0.45) c.use(Rgb{255, 255, 255});
        if (len_mm < 0.92 * bar_mm && seg_mm > 1.3 * 0.75 * ch_mm)
          p.ptex(k, (y0 + y1) / 2, 1, 0, 0.5, t.c_str());
        else if (len_mm < 0.92 * seg_mm && bar_mm > 1.3 * 0.75 * ch_mm)
          p.ptex(k, (y0 + y1) / 2, 0, 1, 0.5, t.c_str());
        p.col0(1);
        p.schr(0, 1.0);
      } else if (b.value_labels) {
        char t[32];
        std::snprintf(t, sizeof t, missing ? "n/a" : "%.2f", v);
        p.schr(0, 0.7);
        p.ptex((l + r) / 2, y1 + (v >= 0 ? 0.045 : -0.05) * (hi - lo), 1, 0, 0.5, t);
        p.schr(0, 1.0);
      }
    }
  }
  p.col0(1);
  p.width(1.0);
  p.box("bc", 0, 0, "bcnstv", 0, 0);
  p.schr(0, K > 3 ? 0.85 : 1.0);
  for (int k = 0; k < K; ++k)
    p.mtex("b", 1.3, (k - xa) / (xb - xa), 0.5, esc(b.categories[k]).c_str());
  p.schr(0, 1.0);
}

// Draws the legend at the top left of `strip`; returns its width and height in mm.
std::pair<double, double> draw_legend(plstream& p, Painter& c, const std::vector<LegendEntry>& es,
                                      const std::string& title, const Box& strip, int ncol, double sample_frac,
                                      double text_scale, double Wmm, double Hmm) {
  std::vector<LegendEntry> all;
  if (!title.empty()) all.push_back({title, "", kInk, LineStyle::None, false});
  all.insert(all.end(), es.begin(), es.end());
  const int n = int(all.size());
  std::vector<PLINT> opt(n), tc(n, 1), bc(n), bp(n, 0), lc(n), ls(n), sc(n), sn(n, 1);
  std::vector<PLFLT> bs(n, 0.9), bw(n, 1.0), lw(n), ss(n, 1.0);
  std::vector<const char*> text(n), sym(n);
  for (int i = 0; i < n; ++i) {
    const auto& e = all[i];
    const int ci = c.index(e.colour);
    opt[i] = (e.box ? PL_LEGEND_COLOR_BOX : 0) | (e.line != LineStyle::None ? PL_LEGEND_LINE : 0) |
             (e.marker.empty() ? 0 : PL_LEGEND_SYMBOL);
    if (!opt[i]) opt[i] = PL_LEGEND_NONE;
    text[i] = all[i].label.c_str();
    bc[i] = lc[i] = sc[i] = ci;
    ls[i] = e.line == LineStyle::Dotted ? 2 : e.line == LineStyle::Dashed ? 3 : 1;
    lw[i] = 2.0;
    sym[i] = all[i].marker.c_str();
  }
  std::vector<std::string> escaped(n);
  for (int i = 0; i < n; ++i) escaped[i] = esc(all[i].label), text[i] = escaped[i].c_str();
  p.vpor(strip.x0, strip.x1, strip.y0, strip.y1);
  p.wind(0, 1, 0, 1);
  PLFLT w, h;
  const int nrow = (n + ncol - 1) / ncol;
  p.legend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX | (ncol > 1 ? PL_LEGEND_ROW_MAJOR : 0),
           PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.0, 0.0, sample_frac, 0, 1, 1, nrow, ncol, n,
           opt.data(), 0.8, text_scale, 1.9, 0.0, tc.data(), text.data(), bc.data(), bp.data(), bs.data(), bw.data(),
           lc.data(), ls.data(), lw.data(), sc.data(), ss.data(), sn.data(), sym.data());
  return {w * (strip.x1 - strip.x0) * Wmm, h * (strip.y1 - strip.y0) * Hmm};
}

// The legend's size in mm, measured by drawing it once into a scratch page of the same size.
std::pair<double, double> measure_legend(const Figure& fig, const std::vector<LegendEntry>& es, double ch,
                                         double Wmm, double Hmm) {
  std::vector<unsigned char> scratch(size_t(fig.width) * fig.height * 3, 255);
  plstream p;
  p.sdev("memcairo");
  p.smem(fig.width, fig.height, scratch.data());
  p.scmap0n(256);
  p.init();
  p.adv(0);
  p.schr(ch, 1.0);
  Painter painter(p);
  const Box strip{0.0, 0.5, 0.0, 1.0};
  return draw_legend(p, painter, es, fig.legend_title, strip, 1, 2.6 * ch / (0.5 * Wmm), 1.0, Wmm, Hmm);
}

// Where the legend goes and what remains for the panels, in normalised page coordinates.
struct PageLayout {
  Box area{0.0, 1.0, 0.0, 1.0};  // the panels (and title)
  Box strip{0, 0, 0, 0};         // the legend
  int ncol = 1;                  // legend columns
  double legend_scale = 1.0;     // shrinks the legend's text when its strip would take too much
  bool legend = false;
};

PageLayout layout_page(const Figure& fig, const std::vector<LegendEntry>& entries, double ch, double Wmm, double Hmm) {
  const double cw = ch / Wmm, chh = ch / Hmm;  // one text height in normalised x and y
  PageLayout l;
  size_t longest = glyphs(fig.legend_title);
  for (auto& e : entries) longest = std::max(longest, glyphs(e.label));
  const double entry_w = ch * (0.64 * double(longest) + 8.0);  // mm: sample, gaps and text
  l.legend = fig.legend != LegendPlace::None && !entries.empty();
  const int nent = int(entries.size()) + (fig.legend_title.empty() ? 0 : 1);
  if (l.legend && fig.legend == LegendPlace::Right) {
    const double want = (measure_legend(fig, entries, ch, Wmm, Hmm).first + 1.2 * ch) / Wmm;
    if (want > 0.42) l.legend_scale = std::max(0.55, 0.42 / want);
    const double w = std::min(0.42, want * l.legend_scale) + 0.4 * cw;
    l.strip = {1.0 - w + 0.3 * cw, 1.0 - 0.4 * cw, 0.05, 1.0 - (fig.title.empty() ? 0.6 : 2.6) * chh};
    l.area.x1 = 1.0 - w;
  } else if (l.legend) {
    l.ncol = std::max(1, std::min(nent, int((Wmm - 2 * ch) / entry_w)));
    const int nrow = (nent + l.ncol - 1) / l.ncol;
    const double h = (nrow * 1.9 + 1.2) * chh;
    l.strip = {0.5 * cw, 1.0 - 0.5 * cw, 0.2 * chh, 0.2 * chh + h};
    l.area.y0 = 0.3 * chh + h;
  }
  if (!fig.title.empty()) l.area.y1 = 1.0 - 2.2 * chh;
  return l;
}

// Panel pn in its cell of the page: its plot, axis labels and title.
void draw_panel(plstream& p, Painter& painter, const Panel& pn, const Box& cell, double ch, double Wmm, double Hmm) {
  const double cw = ch / Wmm, chh = ch / Hmm;
  const double top = (pn.title.empty() ? 0.8 : 2.2) * chh;
  p.col0(1);
  if (pn.kind == PanelKind::XYZ) {
    p.vpor(cell.x0 + 4.5 * cw, cell.x1 - 0.3 * cw, cell.y0 + 0.3 * chh, cell.y1 - top);
    draw_xyz(p, painter, pn, 1.0);
  } else {
    p.vpor(cell.x0 + 6.0 * cw, cell.x1 - 1.2 * cw, cell.y0 + 4.2 * chh, cell.y1 - top);
    if (pn.kind == PanelKind::XY) draw_xy(p, painter, pn, 1.0);
    else {
      PLFLT a, bb, cc2, dd;
      p.gvpd(a, bb, cc2, dd);
      draw_bars(p, painter, pn, ch, (bb - a) * Wmm, (dd - cc2) * Hmm);
    }
    if (!pn.xlabel.empty()) p.mtex("b", pn.kind == PanelKind::Bars ? 3.0 : 3.2, 0.5, 0.5, esc(pn.xlabel).c_str());
    if (!pn.ylabel.empty()) p.mtex("l", 4.4, 0.5, 0.5, esc(pn.ylabel).c_str());
  }
  if (pn.title.empty()) return;
  if (pn.kind == PanelKind::XYZ) {
    p.vpor(cell.x0, cell.x1, cell.y0, cell.y1);
    p.mtex("t", -1.3, 0.5, 0.5, esc(pn.title).c_str());
  } else {
    p.mtex("t", 0.8, 0.5, 0.5, esc(pn.title).c_str());
  }
}

}  // namespace

void draw(const Figure& fig, const std::string& path) {
  validate(fig);
  const char* dev = device_for(path);
  AtomicFile af(path);
  {
    auto pp = std::make_unique<plstream>();
    plstream& p = *pp;
    p.sdev(dev);
    p.sfnam(af.temp_path().c_str());
    p.spage(0, 0, fig.width, fig.height, 0, 0);
    p.scmap0n(256);
    p.scolbg(255, 255, 255);
    p.scol0(1, kInk.r, kInk.g, kInk.b);
    p.init();
    p.adv(0);
    PLFLT mx0, mx1, my0, my1;
    p.gspa(mx0, mx1, my0, my1);
    const double Wmm = mx1 - mx0, Hmm = my1 - my0;
    const double ch = fig.font_scale * std::clamp(std::min(Wmm, Hmm * 1.4) / 52.0, 2.5, 9.0);  // text height, mm
    p.schr(ch, 1.0);
    const double chh = ch / Hmm;
    Painter painter(p);
    const auto entries = legend_entries(fig);
    const PageLayout l = layout_page(fig, entries, ch, Wmm, Hmm);
    if (!fig.title.empty()) {
      p.vpor(0, 1, 0, 1);
      p.wind(0, 1, 0, 1);
      p.col0(1);
      p.schr(0, 1.15);
      p.ptex(0.5, 1.0 - 1.35 * chh, 1, 0, 0.5, esc(fig.title).c_str());
      p.schr(0, 1.0);
    }
    const double cellw = (l.area.x1 - l.area.x0) / fig.cols, cellh = (l.area.y1 - l.area.y0) / fig.rows;
    for (size_t i = 0; i < fig.panels.size(); ++i) {
      const int r = int(i) / fig.cols, c = int(i) % fig.cols;
      const Box cell{l.area.x0 + c * cellw, l.area.x0 + (c + 1) * cellw, l.area.y1 - (r + 1) * cellh, l.area.y1 - r * cellh};
      draw_panel(p, painter, fig.panels[i], cell, ch, Wmm, Hmm);
    }
    if (l.legend) {
      const double sample_frac = 2.6 * ch / ((l.strip.x1 - l.strip.x0) * Wmm);
      draw_legend(p, painter, entries, fig.legend_title, l.strip, l.ncol, sample_frac * l.legend_scale, l.legend_scale, Wmm, Hmm);
    }
  }  // ~plstream ends the stream and closes the file
  std::error_code ec;  // PLplot reports no write errors: an empty or missing file is one
  if (std::filesystem::file_size(af.temp_path(), ec) == 0 || ec)
    throw std::runtime_error("cannot write " + path + " (disk full or not writable)");
  af.commit();
}

}  // namespace cslens::render
