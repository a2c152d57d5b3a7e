#include "core/dataset.hpp"

#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"

namespace cslens {

const std::vector<std::string>& Labels::column(const std::string& f) const {
  if (f == "tool") return tool;
  if (f == "object") return object;
  if (f == "action") return action;
  if (f == "effect") return effect;
  if (f == "name") return name;
  throw std::invalid_argument("unknown label column '" + f +
                              "' (known: tool, object, action, effect, name)");
}

void Labels::append(const Labels& more) {
  for (auto [to, from] : {std::pair{&tool, &more.tool}, {&object, &more.object}, {&action, &more.action},
                          {&effect, &more.effect}, {&name, &more.name}})
    to->insert(to->end(), from->begin(), from->end());
}

void write_labels(H5::Group& g, const Labels& l) {
  for (const char* c : {"tool", "object", "action", "effect", "name"})
    h5::write_strings(g, std::string("labels/") + c, l.column(c));
}

Labels read_labels(const H5::Group& g) {
  Labels l;
  l.tool = h5::read_strings(g, "labels/tool");
  l.object = h5::read_strings(g, "labels/object");
  l.action = h5::read_strings(g, "labels/action");
  l.effect = h5::read_strings(g, "labels/effect");
  l.name = h5::read_strings(g, "labels/name");
  return l;
}

void Dataset::validate(bool with_images) const {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("dataset: " + what);
  };
  need(N >= 0 && T > 0 && H > 0 && W > 0 && C > 0 && D > 0, "non-positive dimension");
  need(!with_images || images.size() == size_t(N) * T * H * W * C, "images size does not match [N, T, H, W, C]");
  need(joints.size() == size_t(N) * T * D, "joints size does not match [N, T, D]");
  need(object_pose.size() == size_t(N) * T * 7, "object_pose size does not match [N, T, 7]");
  for (const char* f : {"tool", "object", "action", "effect", "name"})
    need(labels.column(f).size() == size_t(N), std::string("labels/") + f + " count differs from N");
  need(experiment_name.size() == experiment_sequence.size(), "experiments/name and sequence differ");
  need(goal_images.size() == experiment_name.size() * frame_size(), "experiments/goal size");
}

DatasetWriter::DatasetWriter(const std::string& path, const Dataset& header) : file_(path), header_() {
  header_.N = header.N; header_.T = header.T; header_.H = header.H; header_.W = header.W;
  header_.C = header.C; header_.D = header.D; header_.kind = header.kind; header_.dt = header.dt;
  header_.seed = header.seed; header_.config_json = header.config_json;
  if (header_.N < 0 || header_.T < 1 || header_.H < 1 || header_.W < 1 || header_.C < 1 || header_.D < 1)
    throw std::invalid_argument(path + ": a dataset needs at least one step, pixel and joint");
  h5_ = h5::create(file_.temp_path());
  h5::write_format(h5_, kDatasetFormat, kDatasetVersion);
  h5::set_attr(h5_, "kind", header_.kind);
  h5::set_attr(h5_, "dt", header_.dt);
  h5::set_attr(h5_, "seed", static_cast<int64_t>(header_.seed));
  h5::set_attr(h5_, "config", header_.config_json);
  const hsize_t N = header_.N, T = header_.T;
  h5::write<uint8_t>(h5_, "images", nullptr, {N, T, hsize_t(header_.H), hsize_t(header_.W), hsize_t(header_.C)}, 1);
  h5::write<float>(h5_, "joints", nullptr, {N, T, hsize_t(header_.D)});
  h5::write<float>(h5_, "object_pose", nullptr, {N, T, 7});
}

void DatasetWriter::write(int n0, const Dataset& part) {
  const Dataset& h = header_;
  if (part.T != h.T || part.H != h.H || part.W != h.W || part.C != h.C || part.D != h.D)
    throw std::invalid_argument("DatasetWriter: a part's frame, steps or joints differ from the header's");
  if (n0 < 0 || long(n0) + part.N > h.N)
    throw std::invalid_argument("DatasetWriter: sequences " + std::to_string(n0) + " to " + std::to_string(n0 + part.N) +
                                " are outside the " + std::to_string(h.N) + " of " + file_.target_path());
  if (part.images.size() != size_t(part.N) * part.T * part.frame_size() ||
      part.joints.size() != size_t(part.N) * part.T * part.D || part.object_pose.size() != size_t(part.N) * part.T * 7)
    throw std::invalid_argument("DatasetWriter: a part's arrays do not match its " + std::to_string(part.N) + " sequences");
  h5::write_rows(h5_, "images", hsize_t(n0), hsize_t(part.N), part.images.data());
  h5::write_rows(h5_, "joints", hsize_t(n0), hsize_t(part.N), part.joints.data());
  h5::write_rows(h5_, "object_pose", hsize_t(n0), hsize_t(part.N), part.object_pose.data());
  written_ += part.N;
}

void DatasetWriter::finish(const Dataset& d) {
  if (written_ != header_.N)
    throw std::logic_error("DatasetWriter: " + std::to_string(written_) + " of " + std::to_string(header_.N) +
                           " sequences written to " + file_.target_path());
  Dataset check = header_;  // the labels and experiments against the header's shape
  check.labels = d.labels;
  check.experiment_name = d.experiment_name;
  check.experiment_sequence = d.experiment_sequence;
  check.goal_images = d.goal_images;
  check.joints.resize(size_t(check.N) * check.T * check.D);
  check.object_pose.resize(size_t(check.N) * check.T * 7);
  check.validate(/*with_images=*/false);
  using S = h5::Shape;
  write_labels(h5_, d.labels);
  if (!d.experiment_name.empty()) {
    const hsize_t E = d.experiment_name.size();
    h5::write_strings(h5_, "experiments/name", d.experiment_name);
    h5::write(h5_, "experiments/sequence", d.experiment_sequence.data(), S{E});
    h5::write(h5_, "experiments/goal", d.goal_images.data(), S{E, hsize_t(d.H), hsize_t(d.W), hsize_t(d.C)});
    std::vector<std::string> cols[5];
    for (auto& e : d.expected) {
      cols[0].push_back(e.experiment); cols[1].push_back(e.tool); cols[2].push_back(e.object);
      cols[3].push_back(e.action); cols[4].push_back(e.effect);
    }
    const char* names[5] = {"experiment", "tool", "object", "action", "effect"};
    for (int i = 0; i < 5; ++i) h5::write_strings(h5_, std::string("experiments/expected/") + names[i], cols[i]);
  }
  h5::close(h5_, file_.target_path());  // surfaces write errors before the rename
  file_.commit();
}

void write_dataset(const std::string& path, const Dataset& d) {
  d.validate();
  DatasetWriter w(path, d);
  w.write(0, d);
  w.finish(d);
}

namespace {

// Frames are uint8 RGB: floats in [0, 1] cast to uint8 would be trained on as black frames.
void require_uint8(const H5::H5File& f, const char* name) {
  if (!h5::is_uint8_dataset(f, name))
    throw std::runtime_error(std::string("/") + name + " must be uint8 (0 to 255 RGB); convert float frames in [0, 1] with "
                             "np.round(x * 255).astype(np.uint8)");
}

}  // namespace

h5::Shape dataset_frames_shape(const H5::H5File& f, const std::string& path) {
  h5::check_format(f, path, kDatasetFormat, kDatasetVersion);
  try {
    if (!h5::exists(f, "images")) throw std::runtime_error("missing dataset images");
    require_uint8(f, "images");
    const h5::Shape s = h5::shape_of(f, "images");
    if (s.size() != 5)
      throw std::runtime_error("/images has shape " + h5::shape_str(s) + ", expected [N, T, H, W, C]");
    return s;
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
}

Dataset read_dataset(const std::string& path, bool with_images) {
  H5::H5File f = h5::open_read(path);
  h5::Shape s = dataset_frames_shape(f, path);
  Dataset d;
  try {
    d.kind = h5::has_attr(f, "kind") ? h5::attr_string(f, "kind") : "training";
    d.dt = h5::attr_double(f, "dt");
    d.seed = static_cast<uint64_t>(h5::attr_int(f, "seed"));
    d.config_json = h5::attr_string(f, "config");
    if (h5::exists(f, "experiments/goal")) require_uint8(f, "experiments/goal");
    if (with_images) d.images = h5::read<uint8_t>(f, "images", &s);
    d.N = int(s[0]); d.T = int(s[1]); d.H = int(s[2]); d.W = int(s[3]); d.C = int(s[4]);
    d.joints = h5::read<float>(f, "joints", &s);
    if (s.size() != 3 || int(s[0]) != d.N || int(s[1]) != d.T)
      throw std::runtime_error("/joints has shape " + h5::shape_str(s) + ", expected [" +
                               std::to_string(d.N) + ", " + std::to_string(d.T) + ", D]");
    d.D = int(s[2]);
    d.object_pose = h5::read<float>(f, "object_pose", &s);
    if (s != h5::Shape{hsize_t(d.N), hsize_t(d.T), 7})
      throw std::runtime_error("/object_pose has shape " + h5::shape_str(s) + ", expected [N, T, 7]");
    d.labels = read_labels(f);
    if (h5::exists(f, "experiments/name")) {
      d.experiment_name = h5::read_strings(f, "experiments/name");
      d.experiment_sequence = h5::read<int32_t>(f, "experiments/sequence");
      d.goal_images = h5::read<uint8_t>(f, "experiments/goal", &s);
      // Table II is optional: without it the verdict judges every sequence by the generalised rule.
      if (h5::exists(f, "experiments/expected/experiment")) {
      auto ex = h5::read_strings(f, "experiments/expected/experiment");
      auto tl = h5::read_strings(f, "experiments/expected/tool");
      auto ob = h5::read_strings(f, "experiments/expected/object");
      auto ac = h5::read_strings(f, "experiments/expected/action");
      auto ef = h5::read_strings(f, "experiments/expected/effect");
      for (size_t i = 0; i < ex.size(); ++i) d.expected.push_back({ex[i], tl.at(i), ob.at(i), ac.at(i), ef.at(i)});
      }
    }
    d.validate(with_images);
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return d;
}

}  // namespace cslens
