#include "core/npy.hpp"

#include <cstring>
#include <fstream>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace cslens::npy {

static void write_raw(const std::string& path, const char* descr, const void* data, size_t bytes,
                      const std::vector<size_t>& shape) {
  std::string dims;
  for (size_t i = 0; i < shape.size(); ++i) dims += std::to_string(shape[i]) + (shape.size() == 1 ? "," : (i + 1 < shape.size() ? ", " : ""));
  std::string header = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // Magic (6) + version (2) + header length (2) + header, padded with spaces to a multiple of 64,
  // ending in '\n'.
  size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  AtomicFile af(path);
  {
    std::ofstream out(af.temp_path(), std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + path);
    out.write("\x93NUMPY\x01\x00", 8);
    uint16_t hl = static_cast<uint16_t>(header.size());
    char le[2] = {static_cast<char>(hl & 0xff), static_cast<char>(hl >> 8)};
    out.write(le, 2);
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    out.close();
    if (out.fail()) throw std::runtime_error("cannot write " + path + " (disk full or not writable)");
  }
  af.commit();
}

static size_t count(const std::vector<size_t>& shape) {
  size_t n = 1;
  for (auto d : shape) n *= d;
  return n;
}

void write_u8(const std::string& path, const uint8_t* d, const std::vector<size_t>& shape) {
  write_raw(path, "|u1", d, count(shape), shape);
}
void write_f32(const std::string& path, const float* d, const std::vector<size_t>& shape) {
  write_raw(path, "<f4", d, count(shape) * 4, shape);
}
void write_f64(const std::string& path, const double* d, const std::vector<size_t>& shape) {
  write_raw(path, "<f8", d, count(shape) * 8, shape);
}

// Value of key `key` in the header dict, as raw text up to the next top-level ',' or '}'.
static std::string dict_value(const std::string& h, const std::string& key, const std::string& path) {
  auto k = h.find("'" + key + "'");
  if (k == std::string::npos) throw std::runtime_error(path + ": .npy header has no '" + key + "'");
  auto colon = h.find(':', k);
  size_t i = colon + 1;
  while (i < h.size() && h[i] == ' ') ++i;
  int depth = 0;
  size_t j = i;
  for (; j < h.size(); ++j) {
    char c = h[j];
    if (c == '(' || c == '[') ++depth;
    if (c == ')' || c == ']') --depth;
    if (depth == 0 && (c == ',' || c == '}')) break;
  }
  return h.substr(i, j - i);
}

// Bytes from the stream's position to its end (-1 when it cannot tell), the position kept.
static std::streamoff bytes_left(std::ifstream& in) {
  const std::streampos here = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff left = in.tellg() - here;
  in.seekg(here);
  return in ? left : -1;
}

namespace {

// The header dictionary of the .npy file open in `in`, its length checked against the file first.
std::string read_header(std::ifstream& in, const std::string& path) {
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0)
    throw std::runtime_error(path + ": not a .npy file (bad magic)");
  int major = static_cast<unsigned char>(magic[6]);
  uint32_t hl = 0;
  if (major == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    hl = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    hl = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  } else {
    throw std::runtime_error(path + ": unsupported .npy version " + std::to_string(major));
  }
  // The header length and (below) the shape against the file's bytes, before allocating (fuzz/npy).
  if (const std::streamoff left = bytes_left(in); std::streamoff(hl) > left)
    throw std::runtime_error(path + ": truncated .npy header (" + std::to_string(hl) + " bytes claimed, " +
                             std::to_string(left) + " in the file)");
  std::string h(hl, '\0');
  if (!in.read(h.data(), hl)) throw std::runtime_error(path + ": truncated .npy header");

  return h;
}

// The values of n elements of dtype (kind, size) in raw, as doubles.
std::vector<double> to_doubles(const std::vector<char>& raw, size_t n, char kind, int size) {
  std::vector<double> values(n);
  for (size_t i = 0; i < n; ++i) {
    const char* p = raw.data() + i * size;
    double v = 0;
    if (kind == 'f' && size == 4) { float f; std::memcpy(&f, p, 4); v = f; }
    else if (kind == 'f') { double f; std::memcpy(&f, p, 8); v = f; }
    else if (kind == 'b' || (kind == 'u' && size == 1)) v = static_cast<unsigned char>(*p);
    else if (kind == 'i' && size == 1) v = static_cast<signed char>(*p);
    else if (kind == 'i' && size == 2) { int16_t x; std::memcpy(&x, p, 2); v = x; }
    else if (kind == 'u' && size == 2) { uint16_t x; std::memcpy(&x, p, 2); v = x; }
    else if (kind == 'i' && size == 4) { int32_t x; std::memcpy(&x, p, 4); v = x; }
    else if (kind == 'u' && size == 4) { uint32_t x; std::memcpy(&x, p, 4); v = x; }
    else if (kind == 'i') { int64_t x; std::memcpy(&x, p, 8); v = static_cast<double>(x); }
    else { uint64_t x; std::memcpy(&x, p, 8); v = static_cast<double>(x); }
    values[i] = v;
  }
  return values;
}

}  // namespace

Array read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  const std::string h = read_header(in, path);

  Array a;
  std::string descr = dict_value(h, "descr", path);
  if (descr.size() < 2 || (descr.front() != '\'' && descr.front() != '"'))
    throw std::runtime_error(path + ": structured dtype " + descr + " is not supported; save a plain 2-D numeric array");
  a.dtype = descr.substr(1, descr.size() - 2);
  if (dict_value(h, "fortran_order", path) != "False")
    throw std::runtime_error(path + ": Fortran-ordered arrays are not supported; save with np.ascontiguousarray");
  std::string sh = dict_value(h, "shape", path);
  for (size_t i = 0; i < sh.size();) {
    if (isdigit(static_cast<unsigned char>(sh[i]))) {
      size_t j = i;
      while (j < sh.size() && isdigit(static_cast<unsigned char>(sh[j]))) ++j;
      a.shape.push_back(std::stoull(sh.substr(i, j - i)));
      i = j;
    } else {
      ++i;
    }
  }
  const std::string& d = a.dtype;
  if (d.size() >= 2 && d[1] == 'O')
    throw std::runtime_error(path + ": object arrays (dtype 'O') are refused; save a numeric array");
  if (d.size() < 3) throw std::runtime_error(path + ": unknown dtype '" + d + "'");
  char order = d[0], kind = d[1];
  int size = std::atoi(d.c_str() + 2);
  if (kind == 'O') throw std::runtime_error(path + ": object arrays (dtype 'O') are refused; save a numeric array");
  if (order == '>') throw std::runtime_error(path + ": big-endian dtype '" + d + "' is not supported");
  if (!(kind == 'f' || kind == 'i' || kind == 'u' || kind == 'b') ||
      !(size == 1 || size == 2 || size == 4 || size == 8) || (kind == 'f' && size < 4))
    throw std::runtime_error(path + ": unsupported dtype '" + d + "' (use float32 or float64)");

  size_t n = count(a.shape);
  {
    const long double left = static_cast<long double>(bytes_left(in));
    long double claim = size;
    for (size_t d : a.shape) claim *= static_cast<long double>(d);
    if (claim > left)
      throw std::runtime_error(path + ": its header claims shape (" + sh + ") of " + d + ", more than the " +
                               std::to_string(static_cast<long long>(left)) + " bytes of data in the file");
  }
  std::vector<char> raw(n * size);
  if (!in.read(raw.data(), static_cast<std::streamsize>(raw.size())))
    throw std::runtime_error(path + ": truncated .npy data (expected " + std::to_string(n) + " values)");
  a.values = to_doubles(raw, n, kind, size);
  return a;
}

}  // namespace cslens::npy
