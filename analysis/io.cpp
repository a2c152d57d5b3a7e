#include "analysis/io.hpp"

#include "mtrnn/checkpoint.hpp"
#include "mtrnn/results_io.hpp"

#include <fstream>
#include <stdexcept>

#include "core/h5.hpp"
#include "core/npy.hpp"

namespace cslens::analysis {

const std::vector<std::string>& LabelTable::column(const std::string& name) const {
  auto it = columns.find(name);
  if (it != columns.end()) return it->second;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown label column '" + name + "' in " + source + "; columns: " +
                              (list.empty() ? "(none)" : list));
}

bool split_h5_spec(const std::string& spec, std::string& file, std::string& dataset) {
  size_t p = spec.rfind(":/");
  if (p == std::string::npos || p == 0) return false;
  file = spec.substr(0, p);
  dataset = spec.substr(p + 1);
  return true;
}

char delimiter_for(const std::string& path) {
  auto ends = [&](const char* s) {
    std::string e(s);
    return path.size() >= e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  return ends(".tsv") || ends(".tab") || ends(".TSV") ? '\t' : ',';
}

std::vector<std::string> split_delimited(const std::string& raw, char sep) {
  std::string line = raw;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    char ch = line[i];
    if (quoted) {
      if (ch == '"' && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
      else if (ch == '"') quoted = false;
      else cur += ch;
    } else if (ch == '"') {
      quoted = true;
    } else if (ch == sep) {
      out.push_back(cur), cur.clear();
    } else {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

namespace {

bool parse_double(const std::string& s, double& v) {
  size_t b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  if (b == std::string::npos) return false;
  std::string t = s.substr(b, e - b + 1);
  try {
    size_t pos = 0;
    v = std::stod(t, &pos);
    return pos == t.size();
  } catch (const std::out_of_range&) {
    v = t[0] == '-' ? -HUGE_VAL : HUGE_VAL;  // reported as infinite by check_finite
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

Points load_delimited(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open points file " + path);
  const char sep = delimiter_for(path);
  std::vector<double> v;
  size_t cols = 0, rows = 0, lineno = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto f = split_delimited(line, sep);
    std::vector<double> row(f.size());
    bool numeric = true;
    size_t bad = 0;
    for (size_t c = 0; c < f.size() && numeric; ++c)
      if (!parse_double(f[c], row[c])) numeric = false, bad = c;
    if (!numeric) {
      if (rows == 0 && cols == 0) continue;  // header line
      throw std::runtime_error(path + ": line " + std::to_string(lineno) + ", column " + std::to_string(bad + 1) +
                               ": '" + f[bad] + "' is not a number");
    }
    if (cols == 0) cols = f.size();
    if (f.size() != cols)
      throw std::runtime_error(path + ": line " + std::to_string(lineno) + " has " + std::to_string(f.size()) +
                               " fields, earlier lines " + std::to_string(cols));
    v.insert(v.end(), row.begin(), row.end());
    ++rows;
  }
  if (rows == 0) throw std::runtime_error(path + ": no numeric rows");
  return Eigen::Map<Points>(v.data(), Eigen::Index(rows), Eigen::Index(cols));
}

Points load_h5_points(const std::string& file, const std::string& dataset) {
  H5::H5File f = h5::open_read(file);
  h5::Shape shape;
  std::vector<double> v;
  try {
    v = h5::read<double>(f, dataset, &shape);
  } catch (const std::exception& e) {
    throw h5::in_file(file, e);
  }
  if (shape.size() != 2)
    throw std::runtime_error(file + ":" + dataset + " has shape " + h5::shape_str(shape) +
                             "; points must be a 2-D array [N, D]");
  return Eigen::Map<Points>(v.data(), Eigen::Index(shape[0]), Eigen::Index(shape[1]));
}

}  // namespace

Points load_points(const std::string& spec) {
  Points x;
  std::string file, dataset;
  auto ends = [&](const std::string& e) {
    return spec.size() >= e.size() && spec.compare(spec.size() - e.size(), e.size(), e) == 0;
  };
  if (split_h5_spec(spec, file, dataset)) {
    x = load_h5_points(file, dataset);
  } else if (ends(".npy")) {
    npy::Array a = npy::read(spec);  // refuses object arrays, Fortran order, big-endian
    if (a.shape.size() != 2) {
      std::string s;
      for (auto d : a.shape) s += (s.empty() ? "" : ", ") + std::to_string(d);
      throw std::runtime_error(spec + ": array of shape [" + s + "]; points must be a 2-D array [N, D]");
    }
    x = Eigen::Map<Points>(a.values.data(), Eigen::Index(a.shape[0]), Eigen::Index(a.shape[1]));
  } else if (ends(".h5") || ends(".hdf5")) {
    throw std::invalid_argument(spec + ": name the dataset inside the HDF5 file, e.g. " + spec + ":/cs0");
  } else {
    x = load_delimited(spec);
  }
  check_finite(x, spec);
  return x;
}

LabelTable load_label_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open labels file " + path);
  const char sep = delimiter_for(path);
  LabelTable t;
  t.source = path;
  std::string line;
  size_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    auto f = split_delimited(line, sep);
    if (t.names.empty()) {
      t.names = f;
      for (const auto& n : f) {
        if (t.columns.count(n)) throw std::runtime_error(path + ": header repeats column '" + n + "'");
        t.columns[n];
      }
      continue;
    }
    if (f.size() != t.names.size())
      throw std::runtime_error(path + ": line " + std::to_string(lineno) + " has " + std::to_string(f.size()) +
                               " fields, the header " + std::to_string(t.names.size()));
    for (size_t c = 0; c < f.size(); ++c) t.columns[t.names[c]].push_back(f[c]);
  }
  if (t.names.empty()) throw std::runtime_error(path + ": empty labels file (a header line is required)");
  return t;
}

ModelPoints load_model(const std::string& path) {
  mtrnn::TrainedPoints t = mtrnn::read_trained_points(path);  // format, version, shape, finiteness, label counts
  ModelPoints m;
  m.points = t.cs0;
  m.labels.source = path + ":/labels";
  for (auto& [name, col] : t.labels) {
    m.labels.names.push_back(name);
    m.labels.columns[name] = std::move(col);
  }
  return m;
}

RecognizedPoints load_recognized(const std::string& path) {
  mtrnn::Recognized rec = mtrnn::read_recognized(path);  // format, version, shapes and finiteness
  RecognizedPoints r;
  r.points = rec.cs0;
  r.names = std::move(rec.names);
  return r;
}

}  // namespace cslens::analysis
