#include "nn/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/h5.hpp"
#include "core/paths.hpp"

namespace cslens::nn {

namespace {

h5::Shape to_h5(const std::vector<long>& s) { return h5::Shape(s.begin(), s.end()); }

std::string layer_list(const Cae<float>& m) {
  std::string s;
  for (int i = 0; i < m.num_layers(); ++i) s += (i ? "," : "") + m.layer_name(i);
  return s;
}

void write_checkpoint(H5::H5File& f, const CaeCheckpoint& ck, const std::string& path) {
  const CaeConfig& c = ck.config;
  Cae<float> model(c);
  if (long(ck.params.size()) != model.num_params())
    throw std::invalid_argument("checkpoint: params has " + std::to_string(ck.params.size()) +
                                " values, the architecture needs " + std::to_string(model.num_params()));
  h5::write_format(f, kCaeFormat, kCaeVersion);
  h5::set_attr(f, "height", c.height);
  h5::set_attr(f, "width", c.width);
  h5::set_attr(f, "channels", c.channels);
  h5::set_attr(f, "conv_channels", c.conv_channels_str());
  h5::set_attr(f, "kernel", c.kernel);
  h5::set_attr(f, "stride", c.stride);
  h5::set_attr(f, "padding", c.padding);
  h5::set_attr(f, "hidden", c.hidden);
  h5::set_attr(f, "features", c.features);
  h5::set_attr(f, "parameters", int64_t(model.num_params()));
  h5::set_attr(f, "layers", layer_list(model));
  h5::set_attr(f, "input_scale", "x = uint8 / 255");
  for (int i = 0; i < model.num_layers(); ++i) {
    const auto& l = model.layer(i);
    H5::Group g = h5::require_group(f, model.layer_name(i));
    h5::set_attr(g, "kind", l.kind());
    h5::set_attr(g, "activation", activation_name(model.activation(i)));
    h5::set_attr(g, "in_shape", l.in_shape().str());
    h5::set_attr(g, "out_shape", l.out_shape().str());
    if (l.kind() != "linear") {
      h5::set_attr(g, "kernel", c.kernel);
      h5::set_attr(g, "stride", c.stride);
      h5::set_attr(g, "padding", c.padding);
    }
    for (const ParamView& v : l.params())
      h5::write(g, v.name, ck.params.data() + model.offset(i) + v.offset, to_h5(v.shape));
  }
  const hsize_t E = ck.history.size();
  std::vector<double> tr(E), ho(E), sec(E);
  for (size_t e = 0; e < E; ++e) {
    tr[e] = ck.history[e].train_loss;
    ho[e] = ck.history[e].holdout_loss;
    sec[e] = ck.history[e].seconds;
  }
  h5::write(f, "history/train_loss", tr.data(), {E});
  h5::write(f, "history/holdout_loss", ho.data(), {E});
  h5::write(f, "history/seconds", sec.data(), {E});
  H5::Group t = h5::require_group(f, "training");
  h5::set_attr(t, "seed", int64_t(ck.seed));
  h5::set_attr(t, "batch", ck.batch);
  h5::set_attr(t, "lr", ck.lr);
  h5::set_attr(t, "lr_step_epoch", ck.lr_step_epoch);
  h5::set_attr(t, "lr_step_factor", ck.lr_step_factor);
  h5::set_attr(t, "lr_cosine_epochs", ck.lr_cosine_epochs);
  h5::set_attr(t, "lr_warmup_steps", int64_t(ck.lr_warmup_steps));
  h5::set_attr(t, "holdout", ck.holdout);
  h5::set_attr(t, "augment_hue", ck.augment_hue);
  h5::set_attr(t, "object_weight", ck.object_weight);
  h5::set_attr(t, "epoch_fraction", ck.epoch_fraction);
  h5::set_attr(t, "precision", precision_name(ck.config.precision));  // how it was trained (gemm.hpp)
  h5::set_attr(t, "bf16_epochs", int64_t(ck.bf16_epochs));
  h5::set_attr(t, "parts", int64_t(ck.parts));
  h5::set_attr(t, "buffer_frames", int64_t(ck.buffer_frames));
  h5::set_attr(t, "frames", int64_t(ck.frames));
  h5::set_attr(t, "dataset", recorded_path(ck.dataset, path));
  h5::set_attr(t, "epochs_done", ck.epochs_done());
  h5::set_attr(t, "adam_step", int64_t(ck.adam_step));
  const hsize_t P = ck.params.size();
  if (ck.adam_m.size() == ck.params.size() && ck.adam_v.size() == ck.params.size()) {
    h5::write(t, "adam_m", ck.adam_m.data(), {P});
    h5::write(t, "adam_v", ck.adam_v.data(), {P});
  }
}

std::vector<float> read_exact(const H5::Group& g, const std::string& name, const h5::Shape& want) {
  h5::Shape got;
  std::vector<float> v = h5::read<float>(g, name, &got);
  if (got != want)
    throw std::runtime_error("/" + name + " has shape " + h5::shape_str(got) + ", the architecture in the "
                             "attributes needs " + h5::shape_str(want));
  return v;
}

}  // namespace

void save_checkpoint(const std::string& path, const CaeCheckpoint& ck) {
  ensure_parent_dir(path);
  AtomicFile out(path);
  try {
    H5::H5File f = h5::create(out.temp_path());
    write_checkpoint(f, ck, path);
    h5::close(f, out.target_path());  // surfaces write errors before the rename
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot write CAE checkpoint " + path + ": " + e.getDetailMsg());
  }
  out.commit();
}

CaeCheckpoint load_checkpoint(const std::string& path) {
  H5::H5File f = h5::open_read(path);
  h5::check_format(f, path, kCaeFormat, kCaeVersion);
  CaeCheckpoint ck;
  try {
    CaeConfig& c = ck.config;
    c.height = int(h5::attr_int(f, "height"));
    c.width = int(h5::attr_int(f, "width"));
    c.channels = int(h5::attr_int(f, "channels"));
    c.conv_channels = CaeConfig::parse_channels(h5::attr_string(f, "conv_channels"));
    c.kernel = int(h5::attr_int(f, "kernel"));
    c.stride = int(h5::attr_int(f, "stride"));
    c.padding = int(h5::attr_int(f, "padding"));
    c.hidden = int(h5::attr_int(f, "hidden"));
    c.features = int(h5::attr_int(f, "features"));
    Cae<float> model(c);
    // Every weight is read (each dataset's size checked against the file) before the flat vector
    // the attributes ask for is allocated: damaged attributes must not ask for gigabytes (fuzz/).
    std::vector<std::pair<long, std::vector<float>>> weights;
    for (int i = 0; i < model.num_layers(); ++i)
      for (const ParamView& v : model.layer(i).params()) {
        const std::string name = model.layer_name(i) + "/" + v.name;
        auto data = read_exact(f, name, to_h5(v.shape));
        for (size_t k = 0; k < data.size(); ++k)
          if (!std::isfinite(data[k]))
            throw std::runtime_error("/" + name + " holds a NaN or infinite weight (entry " + std::to_string(k) +
                                     "); the CAE is unusable");
        weights.emplace_back(model.offset(i) + v.offset, std::move(data));
      }
    ck.params.resize(size_t(model.num_params()));
    for (const auto& [offset, data] : weights) std::copy(data.begin(), data.end(), ck.params.data() + offset);
    const auto tr = h5::read<double>(f, "history/train_loss");
    const auto ho = h5::read<double>(f, "history/holdout_loss");
    const auto sec = h5::read<double>(f, "history/seconds");
    if (ho.size() != tr.size() || sec.size() != tr.size())
      throw std::runtime_error("/history datasets have different lengths");
    for (size_t e = 0; e < tr.size(); ++e) ck.history.push_back({tr[e], ho[e], sec[e]});
    H5::Group t = h5::open_group(f, "training");
    ck.seed = uint64_t(h5::attr_int(t, "seed"));
    ck.batch = int(h5::attr_int(t, "batch"));
    ck.lr = h5::attr_double(t, "lr");
    ck.lr_step_epoch = h5::has_attr(t, "lr_step_epoch") ? int(h5::attr_int(t, "lr_step_epoch")) : 0;
    ck.lr_step_factor = h5::has_attr(t, "lr_step_factor") ? h5::attr_double(t, "lr_step_factor") : 1.0;
    ck.lr_cosine_epochs = h5::has_attr(t, "lr_cosine_epochs") ? int(h5::attr_int(t, "lr_cosine_epochs")) : 0;
    if (ck.lr_cosine_epochs < 0)
      throw std::runtime_error(path + ": /training attribute lr_cosine_epochs " + std::to_string(ck.lr_cosine_epochs) +
                               " is negative");
    ck.lr_warmup_steps = h5::has_attr(t, "lr_warmup_steps") ? long(h5::attr_int(t, "lr_warmup_steps")) : 0;
    if (ck.lr_warmup_steps < 0)
      throw std::runtime_error(path + ": /training attribute lr_warmup_steps " + std::to_string(ck.lr_warmup_steps) +
                               " is negative");
    ck.holdout = h5::attr_double(t, "holdout");
    ck.augment_hue = h5::has_attr(t, "augment_hue") ? h5::attr_double(t, "augment_hue") : 0.0;
    ck.object_weight = h5::has_attr(t, "object_weight") ? h5::attr_double(t, "object_weight") : 0.0;
    ck.epoch_fraction = h5::has_attr(t, "epoch_fraction") ? h5::attr_double(t, "epoch_fraction") : 1.0;
    if (!(ck.epoch_fraction > 0 && ck.epoch_fraction <= 1))
      throw std::runtime_error(path + ": /training attribute epoch_fraction " + std::to_string(ck.epoch_fraction) +
                               " is outside (0, 1]");
    if (h5::has_attr(t, "precision")) {  // files written before it existed trained at fp32
      const std::string prec = h5::attr_string(t, "precision");
      try {
        ck.config.precision = parse_precision(prec);
      } catch (const std::invalid_argument&) {
        throw std::runtime_error(path + ": /training attribute precision '" + prec + "' is not fp32 or bf16");
      }
    }
    ck.bf16_epochs = h5::has_attr(t, "bf16_epochs") ? int(h5::attr_int(t, "bf16_epochs")) : 0;  // files before it: none
    if (ck.bf16_epochs < 0)
      throw std::runtime_error(path + ": /training attribute bf16_epochs " + std::to_string(ck.bf16_epochs) + " is negative");
    ck.parts = h5::has_attr(t, "parts") ? int(h5::attr_int(t, "parts")) : 2;
    if (ck.parts < 1 || ck.parts > 4096)
      throw std::runtime_error(path + ": /training attribute parts " + std::to_string(ck.parts) + " is outside [1, 4096]");
    ck.frames = long(h5::attr_int(t, "frames"));
    // Files written before the window existed held every frame in memory.
    ck.buffer_frames = h5::has_attr(t, "buffer_frames") ? long(h5::attr_int(t, "buffer_frames")) : std::max(ck.frames, 65536L);
    if (ck.buffer_frames < 1)
      throw std::runtime_error(path + ": /training attribute buffer_frames " + std::to_string(ck.buffer_frames) + " is below 1");
    ck.dataset = resolve_recorded_path(h5::attr_string(t, "dataset"), path);
    ck.adam_step = long(h5::attr_int(t, "adam_step"));
    if (h5::exists(t, "adam_m")) {
      const h5::Shape P{hsize_t(model.num_params())};
      ck.adam_m = read_exact(t, "adam_m", P);
      ck.adam_v = read_exact(t, "adam_v", P);
    }
  } catch (const H5::Exception& e) {
    throw std::runtime_error(path + ": cannot read the CAE checkpoint (truncated or damaged?): " +
                             e.getDetailMsg());
  } catch (const std::exception& e) {
    throw h5::in_file(path, e);
  }
  return ck;
}

}  // namespace cslens::nn
