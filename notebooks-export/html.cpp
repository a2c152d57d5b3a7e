#include "notebooks-export/html.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/run_layout.hpp"
#include "core/text_file.hpp"
#include "explorer_assets.hpp"
#include "render/composite.hpp"
#include "render/png.hpp"

namespace cslens::exports {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string png_uri(const cv::Mat& bgr) {
  const std::vector<uint8_t> buf = render::encode_png(bgr);
  return "data:image/png;base64," + base64(buf.data(), buf.size());
}

std::string file_uri(const std::string& png) {
  std::ifstream in(png, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string b = ss.str();
  return "data:image/png;base64," + base64(reinterpret_cast<const unsigned char*>(b.data()), b.size());
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}

// j[key] when it is a string (the verdict writes null for an undecided label), else "".
std::string str(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string();
}
bool flag(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_boolean() && j[key].get<bool>();
}
double real(const nlohmann::json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
}

std::string num(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// Rows of numbers: at most 6 significant digits, which is what a plot and its CSV need.
Json rounded(const analysis::Points& m, long row) {
  Json a = Json::array();
  for (long c = 0; c < m.cols(); ++c) a.push_back(std::round(m(row, c) * 1e6) / 1e6);
  return a;
}

// `v`: verdict.json parsed (discarded when the run has none or it cannot be read).
std::string verdict_section(const figures::RunDir& run, const nlohmann::json& v) {
  std::ostringstream h;
  h << "<section id=\"verdict\"><h2>Verdict: was Table II reproduced?</h2>\n";
  if (!run.has("verdict.json")) {
    h << "<p class=\"note\">No verdict: " << esc(run.path("verdict.json")) << " is missing; make it with: <code>"
      << esc(command_for("verdict.json", run.dir())) << "</code></p></section>\n";
    return h.str();
  }
  if (v.is_discarded() || !v.contains("sequences")) return h.str() + "<p class=\"note\">verdict.json could not be read.</p></section>\n";
  std::map<std::string, std::pair<int, int>> per_set;  // satisfied, total
  for (const auto& s : v["sequences"]) {
    auto& c = per_set[str(s, "set")];
    c.first += flag(s, "satisfied"), c.second += 1;
  }
  h << "<p>";
  for (auto& [set, c] : per_set) h << esc(set) << ": <b>" << c.first << " of " << c.second << "</b> satisfied. ";
  h << "(Recognition prior weight " << [&] {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v.contains("recognition") ? real(v["recognition"], "prior_weight") : 0.0);
    return std::string(b);
  }() << "; full reasoning in verdict.md.)</p>\n";
  h << "<table><tr><th>sequence</th><th>tool in hand</th><th>object</th><th>observed effect</th><th>detected tool</th>"
       "<th>object class</th><th>action</th><th>effect</th><th>condition</th></tr>\n";
  for (const auto& s : v["sequences"]) {
    if (str(s, "set") != "experiment") continue;
    h << "<tr><td>" << esc(str(s, "name")) << "</td><td>" << esc(str(s, "tool_in_hand")) << "</td><td>"
      << esc(str(s, "object")) << "</td><td>" << esc(str(s, "observed_effect")) << "</td>";
    for (const char* f : {"tool", "object_class", "action", "effect"}) {
      const nlohmann::json d = s.contains("detected") && s["detected"].contains(f) ? s["detected"][f] : nlohmann::json::object();
      h << "<td>" << esc(str(d, "label")) << " <small>(" << esc(str(d, "status")) << ")</small></td>";
    }
    const bool ok = flag(s, "satisfied");
    h << "<td class=\"" << (ok ? "ok" : "missed") << "\">" << (ok ? "satisfied" : "not satisfied") << "</td></tr>\n";
  }
  h << "</table></section>\n";
  return h.str();
}

std::string metrics_panel(const figures::RunDir& run, const nlohmann::json& v) {
  std::ostringstream h;
  h << "<h3>Cluster metrics of trained Cs(0)</h3>";
  if (!run.has("report.json"))
    return h.str() + "<p class=\"note\">" + esc(run.path("report.json")) + " is missing; make it with: <code>" +
           esc(command_for("report.json", run.dir())) + "</code></p>";
  const auto r = read_json(run.path("report.json"));
  if (r.is_discarded() || !r.contains("factors")) return h.str() + "<p class=\"note\">report.json could not be read.</p>";
  h << "<table><tr><th>factor</th><th>labels</th><th>silhouette</th><th>LOO acc.</th><th>majority</th><th>purity (k-means)</th></tr>";
  for (const auto& f : r["factors"]) {
    h << "<tr><td>" << esc(str(f, "factor")) << "</td><td class=\"num\">" << int(real(f, "labels")) << "</td><td class=\"num\">"
      << num(real(f, "silhouette")) << "</td><td class=\"num\">" << num(real(f, "loo_accuracy"))
      << "</td><td class=\"num\">" << num(real(f, "majority")) << "</td><td class=\"num\">";
    if (f.contains("purity")) h << num(real(f["purity"], "kmeans"));
    h << "</td></tr>";
  }
  h << "</table>";
  if (!v.is_discarded() && v.contains("latent")) {
    const auto& l = v["latent"];
    h << "<p>Pull tasks (" << int(real(l, "pull_tasks")) << "): k-means purity against (tool, pull height) "
      << num(real(l, "pull_purity"), 2) << "; leave-one-out pull height " << num(real(l, "pull_height_loo"), 2)
      << " (majority " << num(real(l, "pull_height_majority"), 2) << ").</p>";
  }
  return h.str();
}

// The figures of figures/README.md, in its order, with its captions.
std::string gallery(const figures::RunDir& run) {
  std::ostringstream h;
  h << "<section id=\"figures\" class=\"gallery\"><h2>Figures</h2>\n";
  const std::string dir = run.path("figures");
  if (!fs::is_regular_file(dir + "/README.md")) {
    h << "<p class=\"note\">" << esc(dir) << "/README.md is missing; make the figures with: <code>cslens figures --run "
      << esc(run.dir()) << " --out " << esc(dir) << "</code></p></section>\n";
    return h.str();
  }
  std::ifstream in(dir + "/README.md");
  std::string line, caption;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) caption.clear();
    else if (line.rfind("![", 0) == 0) {
      const size_t a = line.find("](") + 2, b = line.find(')', a);
      const std::string file = line.substr(a, b - a);
      if (file.size() > 4 && file.substr(file.size() - 4) == ".png" && fs::is_regular_file(dir + "/" + file))
        h << "<figure><img alt=\"" << esc(file) << "\" src=\"" << file_uri(dir + "/" + file) << "\"><figcaption><b>"
          << esc(file) << "</b>: " << esc(caption) << "</figcaption></figure>\n";
    } else if (!line.empty() && line[0] != '-' && line[0] != '#' && caption.empty()) {
      caption = line;
    }
  }
  h << "</section>\n";
  return h.str();
}

Json page_data(const RunExport& r, const std::vector<int>& axes) {
  Json d;
  d["T"] = r.T, d["dt"] = r.dt, d["H"] = r.H, d["W"] = r.W, d["steps"] = r.steps;
  d["factors"] = {"tool", "object", "action", "effect", "kind", "set", "detected_tool", "detected_object_class",
                  "detected_action", "detected_effect", "condition"};
  d["palette"] = categorical_palette(18);
  d["axes"] = axes;  // the figures' components (1-based), the explorer's first view
  Json images = Json::array(), points = Json::array();
  const size_t fs = size_t(r.H) * r.W * 3;
  auto add_image = [&](const uint8_t* rgb) {
    images.push_back(png_uri(render::to_bgr(rgb, r.W, r.H)));
    return int(images.size()) - 1;
  };
  for (const Sequence& s : r.seqs) {
    Json p{{"id", s.set + "/" + s.name}, {"name", s.name}, {"kind", s.kind}, {"set", s.set}, {"source", s.source},
           {"tool", s.tool}, {"object", s.object}, {"action", s.action}, {"effect", s.effect},
           {"detected_tool", s.detected_tool}, {"detected_object_class", s.detected_object_class},
           {"detected_action", s.detected_action}, {"detected_effect", s.detected_effect}, {"condition", s.condition},
           {"frames_predicted", s.frames_predicted}};
    Json frames = Json::array();
    for (size_t k = 0; fs && (k + 1) * fs <= s.frames.size(); ++k) frames.push_back(add_image(s.frames.data() + k * fs));
    p["frames"] = frames;
    p["goal"] = s.goal.size() == fs && fs ? add_image(s.goal.data()) : -1;
    points.push_back(p);
  }
  d["points"] = points;
  d["images"] = images;
  Json bases = Json::array();
  for (const Basis& b : r.bases) {
    Json j{{"name", b.name}, {"title", b.title}};
    Json ratio = Json::array(), scores = Json::array(), traj = Json::array();
    for (int c = 0; c < b.pca.n_components(); ++c) ratio.push_back(b.pca.explained_variance_ratio[c]);
    for (long i = 0; i < b.scores.rows(); ++i) scores.push_back(rounded(b.scores, i));
    for (const auto& t : b.trajectory) {
      Json rows = Json::array();
      for (long k = 0; k < t.rows(); ++k) rows.push_back(rounded(t, k));
      traj.push_back(rows);
    }
    j["ratio"] = ratio, j["scores"] = scores, j["traj"] = traj;
    bases.push_back(j);
  }
  d["bases"] = bases;
  return d;
}

}  // namespace

std::string html_page(const RunExport& r, const figures::RunDir& run, const std::string& components) {
  const std::string name = fs::path(fs::absolute(run.dir())).lexically_normal().filename().string();
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>cslens run " << esc(name)
    << "</title>\n<style>\n" << kExplorerCss << "</style></head>\n<body data-status=\"loading\">\n"
    << "<div id=\"errors\"></div>\n<script>window.addEventListener(\"error\", function (e) {"
       " document.getElementById(\"errors\").textContent += \"script error: \" + e.message + \"\\n\";"
       " document.body.dataset.status = \"error\"; });</script>\n"
    << "<header><h1>cslens run: " << esc(name) << "</h1><p>The CAE + MTRNN model of Saito et al.: the verdict on "
       "Table II, the space of the slow context's initial states Cs(0) with every trained and recognised point, and "
       "every figure. This page needs no network and no server.</p></header>\n";
  if (!r.notes.empty()) {
    h << "<section id=\"notes\">";
    for (const auto& n : r.notes) h << "<p class=\"note\">" << esc(n) << "</p>";
    h << "</section>\n";
  }
  const nlohmann::json verdict =
      run.has("verdict.json") ? read_json(run.path("verdict.json")) : nlohmann::json(nlohmann::json::value_t::discarded);
  h << verdict_section(run, verdict);
  h << "<section id=\"explorer\"><h2>The Cs(0) space</h2>\n"
    << "<p>" << r.count("trained") << " trained and " << r.count("recognised") << " recognised points, in the PCA basis "
       "and sign rule of the figures (scikit-learn's PCA; each axis's largest entry positive); no sampling and no "
       "rescaling of the axes. Drag to rotate, scroll to zoom, hover for labels, click a point for its frames. "
       "Trajectories show the slow context's internal state u<sub>Cs</sub>(t) of the sequence the MTRNN generates "
       "from each Cs(0), in the same basis.</p>\n"
    << "<div class=\"controls\">"
       "<label>basis <select id=\"basis\"></select></label>"
       "<label>x <select id=\"axis-x\"></select></label><label>y <select id=\"axis-y\"></select></label>"
       "<label>z <select id=\"axis-z\"></select></label>"
       "<label>colour by <select id=\"color\"></select></label><span id=\"sets\"></span></div>\n"
    << "<div class=\"controls\"><label><input type=\"checkbox\" id=\"traj\"> trajectories</label>"
       "<input type=\"range\" id=\"time\" min=\"0\" step=\"1\"><span id=\"time-label\"></span>"
       "<button id=\"play\">play</button><button id=\"reset\">reset view</button>"
       "<button id=\"export-png\">PNG</button><button id=\"export-svg\">SVG</button><button id=\"export-csv\">CSV</button></div>\n"
    << "<div class=\"explorer-row\"><svg id=\"scatter\" width=\"560\" height=\"560\" viewBox=\"0 0 560 560\"></svg>"
       "<div class=\"side\"><div id=\"legend\"></div><div id=\"metrics\">" << metrics_panel(run, verdict) << "</div></div></div>\n"
    << "<div id=\"status\"></div><div id=\"details\"></div></section>\n";
  h << gallery(run);
  h << "<div id=\"tooltip\"></div>\n<script type=\"application/json\" id=\"cslens-data\">";
  std::vector<int> axes{1, 2, 3};
  if (!r.bases.empty()) {
    try {
      const auto c = analysis::parse_components(components, r.bases[0].pca.n_components());
      if (c.size() == 3) axes = {c[0] + 1, c[1] + 1, c[2] + 1};
    } catch (const std::invalid_argument&) {  // fewer components than the figures use: the first three
    }
    for (int& a : axes) a = std::min(a, r.bases[0].pca.n_components());
  }
  std::string data = page_data(r, axes).dump();
  for (size_t p = data.find("</"); p != std::string::npos; p = data.find("</", p + 3)) data.replace(p, 2, "<\\/");
  h << data << "</script>\n<script>\n" << kExplorerJs << "</script>\n</body></html>\n";
  return h.str();
}

void write_html(const RunExport& r, const figures::RunDir& run, const std::string& out, const std::string& components) {
  write_text_file(out, html_page(r, run, components));
}

}  // namespace cslens::exports
