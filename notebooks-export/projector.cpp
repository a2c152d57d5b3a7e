#include "notebooks-export/projector.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "core/text_file.hpp"
#include "render/composite.hpp"

namespace cslens::exports {
namespace {

// A metadata field: tabs and newlines would break the TSV, so they become spaces.
std::string field(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

void row(std::ostringstream& os, const float* v, int n) {
  char b[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%.9g", double(v[i]));
    os << (i ? "\t" : "") << b;
  }
  os << '\n';
}

// The final frame a row shows: recorded for trained points, predicted for recognised ones.
const uint8_t* final_frame(const RunExport& r, const Sequence& s) {
  const size_t fs = size_t(r.H) * r.W * 3;
  if (s.kind == "trained") return s.goal.empty() ? nullptr : s.goal.data();
  return s.frames.size() >= fs && r.steps.back() == r.T - 1 ? s.frames.data() + s.frames.size() - fs : nullptr;
}

// Embedding 1, Cs(0): its tensor and metadata TSVs.
std::pair<std::string, std::string> cs0_tables(const RunExport& r) {
  std::ostringstream t, m;
  m << "name\ttool\tobject\taction\teffect\tkind\tset\tdetected_tool\tdetected_object_class\tdetected_action\t"
       "detected_effect\tcondition\n";
  for (const Sequence& s : r.seqs) {
    char b[32];
    for (size_t i = 0; i < s.cs0.size(); ++i) {
      std::snprintf(b, sizeof b, "%.17g", s.cs0[i]);
      t << (i ? "\t" : "") << b;
    }
    t << '\n';
    for (const std::string* f : {&s.name, &s.tool, &s.object, &s.action, &s.effect, &s.kind, &s.set, &s.detected_tool,
                                 &s.detected_object_class, &s.detected_action, &s.detected_effect})
      m << field(*f) << '\t';
    m << field(s.condition) << '\n';
  }
  return {t.str(), m.str()};
}

// The sprite: square thumbnails of side `side`, the frame centred on a transparent pad, in a square
// grid of `cols` columns.
cv::Mat sprite_image(const RunExport& r, int cols, int side) {
  const int N = int(r.seqs.size());
  cv::Mat img(cols * side, cols * side, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  const double scale = double(side) / std::max(r.H, r.W);
  const int w = std::max(1, int(std::lround(r.W * scale))), h = std::max(1, int(std::lround(r.H * scale)));
  for (int i = 0; i < N; ++i) {
    const uint8_t* f = final_frame(r, r.seqs[i]);
    cv::Mat thumb;
    if (f) {
      cv::resize(render::to_bgr(f, r.W, r.H), thumb, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    } else {
      thumb = cv::Mat(h, w, CV_8UC3, cv::Scalar(200, 200, 200));  // grey: no frame in this run
    }
    cv::Mat bgra;
    cv::cvtColor(thumb, bgra, cv::COLOR_BGR2BGRA);
    const int x = (i % cols) * side + (side - w) / 2, y = (i / cols) * side + (side - h) / 2;
    bgra.copyTo(img(cv::Rect(x, y, w, h)));
  }
  return img;
}

// projector_config.pbtxt: Cs(0) (with the sprite when there is one) and the three per-step embeddings.
std::string projector_config(const RunExport& r, bool sprite, int side) {
  const int N = int(r.seqs.size());
  std::ostringstream c;
  c << "embeddings {\n  tensor_name: \"Cs(0), trained and recognised\"\n  tensor_path: \"tensors.tsv\"\n"
    << "  tensor_shape: " << N << "\n  tensor_shape: " << r.n_cs << "\n  metadata_path: \"metadata.tsv\"\n";
  if (sprite)
    c << "  sprite {\n    image_path: \"sprite.png\"\n    single_image_dim: " << side << "\n    single_image_dim: " << side
      << "\n  }\n";
  c << "}\n";
  const long steps = long(N) * r.T;
  for (auto [name, file, dim] : {std::tuple<const char*, const char*, int>{"image features per step", "steps_features.tsv", r.F},
                                 {"fast context Cf per step", "steps_cf.tsv", r.n_cf},
                                 {"slow context Cs per step", "steps_cs.tsv", r.n_cs}})
    c << "embeddings {\n  tensor_name: \"" << name << "\"\n  tensor_path: \"" << file << "\"\n  tensor_shape: " << steps
      << "\n  tensor_shape: " << dim << "\n  metadata_path: \"steps_metadata.tsv\"\n}\n";
  return c.str();
}

}  // namespace

std::vector<std::string> write_projector(const RunExport& r, const std::string& out_dir, const ProjectorOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  auto path = [&](const std::string& f) { return (fs::path(out_dir) / f).string(); };
  std::vector<std::string> written;
  auto text = [&](const std::string& f, const std::string& s) {
    write_text_file(path(f), s);
    written.push_back(path(f));
  };
  const auto [tensors, metadata] = cs0_tables(r);
  text("tensors.tsv", tensors);
  text("metadata.tsv", metadata);

  const int cols = int(std::ceil(std::sqrt(double(r.seqs.size()))));
  int side = o.thumbnail > 0 ? o.thumbnail : std::max(r.H, r.W);
  if (cols * side > 8192) side = 8192 / cols;
  const bool sprite = r.H > 0 && side > 0;
  if (sprite) {
    render::write_png(path("sprite.png"), sprite_image(r, cols, side));
    written.push_back(path("sprite.png"));
  }

  // Embedding 2-4: every step of every sequence, drawn as trajectories.
  std::ostringstream sf, scf, scs, sm;
  sm << "name\tkind\tset\tt\t__seq_next__\n";
  long index = 0;
  for (const Sequence& s : r.seqs) {
    for (int k = 0; k < r.T; ++k, ++index) {
      row(sf, s.features.data() + size_t(k) * r.F, r.F);
      row(scf, s.cf.data() + size_t(k) * r.n_cf, r.n_cf);
      row(scs, s.cs.data() + size_t(k) * r.n_cs, r.n_cs);
      sm << field(s.name) << '\t' << s.kind << '\t' << s.set << '\t' << k << '\t';
      if (k + 1 < r.T) sm << index + 1;
      sm << '\n';
    }
  }
  text("steps_features.tsv", sf.str());
  text("steps_cf.tsv", scf.str());
  text("steps_cs.tsv", scs.str());
  text("steps_metadata.tsv", sm.str());
  text("projector_config.pbtxt", projector_config(r, sprite, side));
  return written;
}

}  // namespace cslens::exports
