#include "core/h5.hpp"

#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <csetjmp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace cslens::h5 {
namespace {

// HDF5 1.10 follows the offsets of a corrupted global heap (where variable-length strings live)
// without checking them and faults. Reading such strings runs under a guard: on a fault the
// library's state is no longer to be trusted (even its destructors may crash), so the program ends
// here with a message naming the file and the dataset and exit code 1, as main() does for errors.
// The same library loops forever on some damaged heaps (found by fuzz/): a string read that has
// not ended after kStringReadMs is taken for one of those.
thread_local sigjmp_buf* g_guard = nullptr;
#ifdef CSLENS_FUZZ_LONG
// The fuzz-long preset keeps these guards, for the fuzzers' speed: a string read gets 0.2 s (each of
// HDF5's hangs then costs the run a fifth of a second, not libFuzzer's one-second timeout) and the
// program ends in abort(), which libFuzzer keeps as a finding for fuzz/run-long to replay under ASan.
constexpr long kStringReadMs = 200;
#else
constexpr long kStringReadMs = 10000;
#endif

[[noreturn]] void end_program() {
  std::fflush(nullptr);
#ifdef CSLENS_FUZZ_LONG
  // libFuzzer's report of the abort may itself deadlock on a heap that HDF5 damaged (in malloc's
  // lock); SIGALRM's default action then ends the process 5 s later.
  g_guard = nullptr;
  std::signal(SIGALRM, SIG_DFL);
  alarm(5);
  std::abort();
#endif
  std::_Exit(1);
}

void on_fault(int sig) {
  if (g_guard) siglongjmp(*g_guard, sig);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// Outside the string reads, a fault inside HDF5 on a damaged file (it follows offsets it has not
// checked) ends the program with a message naming the last file opened for reading, never a bare
// signal. (Installed at the first read; it replaces the default action of SIGSEGV and SIGBUS.)
char g_reading[4096] = "";

void on_fault_reading(int sig) {
  const char* what = sig == SIGBUS ? "bus error" : "segmentation fault";
  std::fprintf(stderr,
               "cslens: error: %s after reading %s: a damaged HDF5 file makes the HDF5 library fault; "
               "check that file (h5dump) or write it again\n",
               what, g_reading[0] ? g_reading : "an HDF5 file");
  end_program();
}

void note_reading(const std::string& path) {
  std::snprintf(g_reading, sizeof g_reading, "%s", path.c_str());
#ifdef CSLENS_FUZZING
  return;  // the fuzzers' sanitizers report the fault themselves, with its stack (fuzz/classify)
#endif
  static bool installed = false;
  if (installed) return;
  installed = true;
  struct sigaction act {};
  act.sa_handler = on_fault_reading;
  sigemptyset(&act.sa_mask);
  sigaction(SIGSEGV, &act, nullptr);
  sigaction(SIGBUS, &act, nullptr);
}

template <class F>
void guarded(const std::string& file, const std::string& what, F&& read) {
#ifdef CSLENS_FUZZING
  // Under the fuzzers a fault or a hang is left to the sanitizer and to libFuzzer's -timeout, which
  // report it with the stack that fuzz/classify sorts by (HDF5's own or ours).
  (void)file, (void)what;
  read();
  return;
#endif
  // The message is made before the read: a fault may have damaged the heap that `file` and `what`
  // live on (found by fuzz/run-long: printing them faulted again).
  thread_local char message[sizeof g_reading + 256];
  std::snprintf(message, sizeof message, "%s: %s is corrupted", file.c_str(), what.c_str());
  sigjmp_buf env;
  struct sigaction act {}, old_segv {}, old_bus {}, old_alrm {};
  act.sa_handler = on_fault;
  sigemptyset(&act.sa_mask);
  sigaction(SIGSEGV, &act, &old_segv);
  sigaction(SIGBUS, &act, &old_bus);
  sigaction(SIGALRM, &act, &old_alrm);
  itimerval timer {}, old_timer {};
  timer.it_value.tv_sec = kStringReadMs / 1000;
  timer.it_value.tv_usec = kStringReadMs % 1000 * 1000;
  setitimer(ITIMER_REAL, &timer, &old_timer);
  auto disarm = [&] {  // the timer off before its handler goes: a late SIGALRM would end the run
    const itimerval off{};
    setitimer(ITIMER_REAL, &off, nullptr);
    sigaction(SIGSEGV, &old_segv, nullptr);
    sigaction(SIGBUS, &old_bus, nullptr);
    sigaction(SIGALRM, &old_alrm, nullptr);
    g_guard = nullptr;
  };
  auto restore = [&] {  // and the old timer back after it
    disarm();
    setitimer(ITIMER_REAL, &old_timer, nullptr);
  };
  if (const int sig = sigsetjmp(env, 1); sig != 0) {
    // Disarmed first: with the guard still set, a fault while reporting jumped back here, and the
    // program faulted and reported for ever (found by fuzz/run-long). A fault from here on ends the
    // program through the handler that was there before the guard.
    disarm();
    std::fprintf(stderr, "cslens: error: %s (%s)\n", message,
                 sig == SIGALRM ? "reading its strings did not end: its string heap is damaged"
                                : "its strings point outside the file's string heap");
    end_program();
  }
  g_guard = &env;
  try {
    read();
  } catch (...) {
    restore();
    throw;
  }
  restore();
}

// Runs one read and turns HDF5's C++ exceptions (which do not derive from std::exception) into the
// toolkit's error, naming the file and the object: nothing HDF5 throws leaves lib/core as itself.
template <class F>
auto translated(const H5::H5Location& where, const std::string& what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const H5::Exception& e) {
    std::string file;
    try {
      file = where.getFileName();
    } catch (const H5::Exception&) {
      file = "HDF5 file";
    }
    throw std::runtime_error(file + ": cannot read " + what + " (damaged or not written by cslens): " + e.getDetailMsg());
  }
}

}  // namespace

void quiet() { H5::Exception::dontPrint(); }

std::runtime_error in_file(const std::string& path, const std::exception& e) {
  const std::string what = e.what();
  return std::runtime_error(what.rfind(path + ": ", 0) == 0 ? what : path + ": " + what);
}

H5::H5File open_read(const std::string& path) {
  quiet();
  note_reading(path);
  try {
    return H5::H5File(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot open " + path + " as HDF5 (missing, truncated or not HDF5)");
  }
}

H5::H5File create(const std::string& path) {
  quiet();
  try {
    return H5::H5File(path, H5F_ACC_TRUNC);
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot create HDF5 file " + path + ": " + e.getDetailMsg());
  }
}

void close(H5::H5File& f, const std::string& target) {
  try {
    f.flush(H5F_SCOPE_GLOBAL);
    f.close();
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot write " + target + ": " + e.getDetailMsg() +
                             " (the disk may be full; the previous file, if any, is kept)");
  }
}

bool exists(const H5::Group& g, const std::string& path) {
  // Walk the path so that a missing intermediate group is "false", not an error.
  std::string prefix;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    prefix += (prefix.empty() ? "" : "/") + part;
    if (H5Lexists(g.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

H5::Group require_group(H5::Group& g, const std::string& path) {
  std::string prefix;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '/')) {
    if (part.empty()) continue;
    prefix += (prefix.empty() ? "" : "/") + part;
    if (H5Lexists(g.getId(), prefix.c_str(), H5P_DEFAULT) <= 0) {
      // No modification times in object headers, so that equal content gives equal bytes.
      hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
      H5Pset_obj_track_times(gcpl, 0);
      hid_t id = H5Gcreate2(g.getId(), prefix.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT);
      H5Pclose(gcpl);
      if (id < 0) throw std::runtime_error("cannot create group " + prefix);
      H5Gclose(id);
    }
  }
  return g.openGroup(path);
}

H5::Group open_group(const H5::Group& g, const std::string& path) {
  return translated(g, "group " + path, [&] {
    if (!exists(g, path)) throw std::runtime_error("missing group " + path);
    if (g.childObjType(path) != H5O_TYPE_GROUP) throw std::runtime_error(path + " is not a group");
    return g.openGroup(path);
  });
}

std::vector<std::string> member_names(const H5::Group& g) {
  return translated(g, "the members of a group", [&] {
    std::vector<std::string> names;
    const hsize_t n = g.getNumObjs();
    for (hsize_t i = 0; i < n; ++i) names.push_back(g.getObjnameByIdx(i));
    return names;
  });
}

static H5::DataSet open_dataset(const H5::Group& g, const std::string& name) {
  if (!exists(g, name)) throw std::runtime_error("missing dataset " + name);
  if (g.childObjType(name) != H5O_TYPE_DATASET) throw std::runtime_error(name + " is not a dataset");
  return g.openDataSet(name);
}

bool is_string_dataset(const H5::Group& g, const std::string& name) {
  return translated(g, "dataset " + name, [&] { return open_dataset(g, name).getTypeClass() == H5T_STRING; });
}

bool is_uint8_dataset(const H5::Group& g, const std::string& name) {
  return translated(g, "dataset " + name, [&] {
    const H5::DataSet ds = open_dataset(g, name);
    if (ds.getTypeClass() != H5T_INTEGER) return false;
    const H5::IntType t = ds.getIntType();
    return t.getSize() == 1 && t.getSign() == H5T_SGN_NONE;
  });
}

// Creates, writes and closes one dataset with the C API: a failure (a full disk shows at the
// close) throws once, naming the file and the dataset, instead of a destructor printing it.
static void write_dataset_c(H5::Group& g, const std::string& name, hid_t type, hid_t space, hid_t props,
                            const void* data) {
  const hid_t ds = H5Dcreate2(g.getId(), name.c_str(), type, space, H5P_DEFAULT, props, H5P_DEFAULT);
  bool ok = ds >= 0;
  if (ok && data) ok = H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  if (ds >= 0) ok = H5Dclose(ds) >= 0 && ok;
  if (!ok) {
    throw std::runtime_error("cannot write " + target_of(g.getFileName()) + " (dataset /" + name +
                             "; the disk may be full; the previous file, if any, is kept)");
  }
}

template <class T>
void write(H5::Group& g, const std::string& name, const T* data, const Shape& shape,
           hsize_t chunk_rows) {
  H5::DataSpace space(static_cast<int>(shape.size()), shape.data());
  H5::DSetCreatPropList props;
  H5Pset_obj_track_times(props.getId(), 0);  // reproducible bytes: no timestamps
  if (chunk_rows > 0 && !shape.empty() && shape[0] > 0) {
    Shape chunk = shape;
    chunk[0] = std::min<hsize_t>(chunk_rows, shape[0]);
    props.setChunk(static_cast<int>(chunk.size()), chunk.data());
    props.setDeflate(4);
  }
  auto slash = name.rfind('/');
  try {
    if (slash != std::string::npos && slash > 0) require_group(g, name.substr(0, slash));
  } catch (const H5::Exception& e) {
    throw std::runtime_error("cannot write " + g.getFileName() + ":/" + name + ": " + e.getDetailMsg());
  }
  write_dataset_c(g, name, native_type<T>().getId(), space.getId(), props.getId(), data);
}

Shape shape_of(const H5::Group& g, const std::string& name) {
  return translated(g, "dataset /" + name, [&] {
    H5::DataSet ds = open_dataset(g, name);
    H5::DataSpace space = ds.getSpace();
    Shape shape(space.getSimpleExtentNdims());
    space.getSimpleExtentDims(shape.data());
    return shape;
  });
}

// The length of the file that holds `g` (0 when HDF5 cannot tell).
static hsize_t file_bytes_of(const H5::Group& g) {
  hsize_t bytes = 0;
  if (const hid_t fid = H5Iget_file_id(g.getId()); fid >= 0) {
    H5Fget_filesize(fid, &bytes);
    H5Fclose(fid);
  }
  return bytes;
}

// The bytes a dataset of `n` elements of `elem` bytes claims, checked against what the file can
// hold before anything is allocated: a damaged header must not ask for gigabytes. Unfiltered data
// cannot be larger than the file; deflate packs at most 1032:1.
static void check_claim(const H5::Group& g, const H5::DataSet& ds, const std::string& name, const Shape& shape,
                        size_t elem) {
  const hsize_t file_bytes = file_bytes_of(g);
  const hid_t dcpl = H5Dget_create_plist(ds.getId());
  const bool filtered = dcpl >= 0 && H5Pget_nfilters(dcpl) > 0;
  if (dcpl >= 0) H5Pclose(dcpl);
  const long double claim = [&] {
    long double c = elem;
    for (auto d : shape) c *= static_cast<long double>(d);
    return c;
  }();
  const long double room = static_cast<long double>(file_bytes) * (filtered ? 1032.0L : 1.0L) + 4096.0L;
  if (claim > room) {
    std::ostringstream m;
    m << g.getFileName() << ": dataset /" << name << " claims shape " << shape_str(shape) << " ("
      << static_cast<double>(claim) << " bytes), more than the file's " << file_bytes
      << " bytes can hold (damaged header?)";
    throw std::runtime_error(m.str());
  }
}

template <class T>
std::vector<T> read(const H5::Group& g, const std::string& name, Shape* shape_out) {
  return translated(g, "dataset /" + name, [&] {
    H5::DataSet ds = open_dataset(g, name);
    H5T_class_t cls = ds.getTypeClass();
    if (cls != H5T_INTEGER && cls != H5T_FLOAT)
      throw std::runtime_error("dataset " + name + " is not numeric");
    Shape shape = shape_of(g, name);
    check_claim(g, ds, name, shape, std::max<size_t>(1, ds.getDataType().getSize()));
    size_t n = 1;
    for (auto d : shape) n *= d;
    std::vector<T> out(n);
    try {
      if (n > 0) ds.read(out.data(), native_type<T>());
    } catch (const H5::Exception& e) {
      throw std::runtime_error("cannot read dataset " + name + " (truncated file?): " +
                               e.getDetailMsg());
    }
    if (shape_out) *shape_out = shape;
    return out;
  });
}

// The selection of rows [row0, row0 + rows) of `ds`, checked against its shape.
static H5::DataSpace row_selection(const H5::DataSet& ds, const std::string& file, const std::string& name,
                                   hsize_t row0, hsize_t rows, Shape& count) {
  H5::DataSpace space = ds.getSpace();
  Shape shape(space.getSimpleExtentNdims());
  space.getSimpleExtentDims(shape.data());
  if (shape.empty() || row0 + rows > shape[0])
    throw std::runtime_error(file + ": rows " + std::to_string(row0) + " to " + std::to_string(row0 + rows) +
                             " of dataset /" + name + " with shape " + shape_str(shape) + " do not exist");
  Shape start(shape.size(), 0);
  start[0] = row0;
  count = shape;
  count[0] = rows;
  space.selectHyperslab(H5S_SELECT_SET, count.data(), start.data());
  return space;
}

template <class T>
void write_rows(H5::Group& g, const std::string& name, hsize_t row0, hsize_t rows, const T* data) {
  if (rows == 0) return;
  const std::string target = target_of(g.getFileName());
  bool ok = false;
  try {
    const H5::DataSet ds = g.openDataSet(name);
    Shape count;
    const H5::DataSpace file_space = row_selection(ds, target, name, row0, rows, count);
    const H5::DataSpace mem(static_cast<int>(count.size()), count.data());
    ok = H5Dwrite(ds.getId(), native_type<T>().getId(), mem.getId(), file_space.getId(), H5P_DEFAULT, data) >= 0;
  } catch (const H5::Exception&) {
    ok = false;
  }
  if (!ok)
    throw std::runtime_error("cannot write " + target + " (rows " + std::to_string(row0) + " to " +
                             std::to_string(row0 + rows) + " of dataset /" + name +
                             "; the disk may be full; the previous file, if any, is kept)");
}

template <class T>
void read_rows(const H5::Group& g, const std::string& name, hsize_t row0, hsize_t rows, T* out) {
  if (rows == 0) return;
  translated(g, "dataset /" + name, [&] {
    H5::DataSet ds = open_dataset(g, name);
    const H5T_class_t cls = ds.getTypeClass();
    if (cls != H5T_INTEGER && cls != H5T_FLOAT) throw std::runtime_error("dataset " + name + " is not numeric");
    Shape count;
    H5::DataSpace file_space = row_selection(ds, g.getFileName(), name, row0, rows, count);
    H5::DataSpace mem(static_cast<int>(count.size()), count.data());
    try {
      ds.read(out, native_type<T>(), mem, file_space);
    } catch (const H5::Exception& e) {
      throw std::runtime_error("cannot read rows " + std::to_string(row0) + " to " + std::to_string(row0 + rows) +
                               " of dataset " + name + " (truncated file?): " + e.getDetailMsg());
    }
    return 0;
  });
}

#define CSLENS_H5_INSTANTIATE(T)                                                            \
  template void write<T>(H5::Group&, const std::string&, const T*, const Shape&, hsize_t); \
  template std::vector<T> read<T>(const H5::Group&, const std::string&, Shape*);            \
  template void write_rows<T>(H5::Group&, const std::string&, hsize_t, hsize_t, const T*); \
  template void read_rows<T>(const H5::Group&, const std::string&, hsize_t, hsize_t, T*);
CSLENS_H5_INSTANTIATE(float)
CSLENS_H5_INSTANTIATE(double)
CSLENS_H5_INSTANTIATE(uint8_t)
CSLENS_H5_INSTANTIATE(int32_t)
CSLENS_H5_INSTANTIATE(int64_t)
#undef CSLENS_H5_INSTANTIATE

static H5::StrType utf8_vlen() {
  H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
  t.setCset(H5T_CSET_UTF8);
  return t;
}

void write_strings(H5::Group& g, const std::string& name, const std::vector<std::string>& s) {
  std::vector<const char*> ptrs;
  for (auto& x : s) ptrs.push_back(x.c_str());
  hsize_t n = s.size();
  H5::DataSpace space(1, &n);
  auto slash = name.rfind('/');
  if (slash != std::string::npos && slash > 0) require_group(g, name.substr(0, slash));
  H5::DSetCreatPropList props;
  H5Pset_obj_track_times(props.getId(), 0);
  const H5::StrType type = utf8_vlen();
  write_dataset_c(g, name, type.getId(), space.getId(), props.getId(), n > 0 ? ptrs.data() : nullptr);
}

std::vector<std::string> read_strings(const H5::Group& g, const std::string& name) {
  return translated(g, "dataset /" + name, [&] {
    H5::DataSet ds = open_dataset(g, name);
    if (ds.getTypeClass() != H5T_STRING)
      throw std::runtime_error("dataset " + name + " does not hold strings");
    H5::DataSpace space = ds.getSpace();
    hsize_t n = space.getSimpleExtentNpoints();
    H5::StrType ft = ds.getStrType();
    // A variable-length string takes at least its 16-byte heap reference in the file.
    check_claim(g, ds, name, Shape{n}, ft.isVariableStr() ? 16 : ft.getSize());
    std::vector<std::string> out;
    if (ft.isVariableStr()) {
      std::vector<char*> ptrs(n, nullptr);
      H5::StrType mt(H5::PredType::C_S1, H5T_VARIABLE);
      mt.setCset(ft.getCset());
      // The strings' total length from the heap, before HDF5 allocates it (a damaged heap claims
      // gigabytes; found by fuzz/): a heap holds no more than the file.
      hsize_t need = 0;
      if (n > 0)
        guarded(g.getFileName(), "dataset /" + name, [&] {
          if (H5Dvlen_get_buf_size(ds.getId(), mt.getId(), space.getId(), &need) < 0) need = 0;
        });
      const hsize_t file_bytes = file_bytes_of(g);
      if (need > file_bytes + 4096)
        throw std::runtime_error(g.getFileName() + ": dataset /" + name + " claims " + std::to_string(need) +
                                 " bytes of strings, more than the file's " + std::to_string(file_bytes) + " (damaged heap?)");
      if (n > 0) guarded(g.getFileName(), "dataset /" + name, [&] { ds.read(ptrs.data(), mt); });
      for (auto* p : ptrs) out.emplace_back(p ? p : "");
      if (n > 0) H5Dvlen_reclaim(mt.getId(), space.getId(), H5P_DEFAULT, ptrs.data());
    } else {
      size_t len = ft.getSize();
      std::vector<char> buf(n * len);
      if (n > 0) ds.read(buf.data(), ft);
      for (hsize_t i = 0; i < n; ++i) {
        std::string s(buf.data() + i * len, len);
        s.erase(s.find_last_not_of(std::string("\0 ", 2)) + 1);
        out.push_back(s);
      }
    }
    return out;
  });
}

void set_attr(H5::H5Object& o, const std::string& name, const std::string& value) {
  if (o.attrExists(name)) o.removeAttr(name);
  H5::StrType t = utf8_vlen();
  H5::Attribute a = o.createAttribute(name, t, H5::DataSpace(H5S_SCALAR));
  const char* p = value.c_str();
  a.write(t, &p);
}

void set_attr(H5::H5Object& o, const std::string& name, double value) {
  if (o.attrExists(name)) o.removeAttr(name);
  H5::Attribute a = o.createAttribute(name, H5::PredType::NATIVE_DOUBLE, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void set_attr(H5::H5Object& o, const std::string& name, int64_t value) {
  if (o.attrExists(name)) o.removeAttr(name);
  H5::Attribute a = o.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR));
  a.write(H5::PredType::NATIVE_INT64, &value);
}

bool has_attr(const H5::H5Object& o, const std::string& name) {
  return translated(o, "attribute " + name, [&] { return o.attrExists(name); });
}

static H5::Attribute open_attr(const H5::H5Object& o, const std::string& name) {
  if (!o.attrExists(name)) throw std::runtime_error("missing attribute " + name);
  return o.openAttribute(name);
}

std::string attr_string(const H5::H5Object& o, const std::string& name) {
  return translated(o, "attribute " + name, [&] {
    H5::Attribute a = open_attr(o, name);
    if (a.getTypeClass() != H5T_STRING) throw std::runtime_error("attribute " + name + " is not a string");
    H5::StrType t = a.getStrType();
    std::string out;
    guarded(o.getFileName(), "attribute " + name, [&] { a.read(t, out); });
    return out;
  });
}

double attr_double(const H5::H5Object& o, const std::string& name) {
  return translated(o, "attribute " + name, [&] {
    H5::Attribute a = open_attr(o, name);
    double v = 0;
    a.read(H5::PredType::NATIVE_DOUBLE, &v);
    return v;
  });
}

int64_t attr_int(const H5::H5Object& o, const std::string& name) {
  return translated(o, "attribute " + name, [&] {
    H5::Attribute a = open_attr(o, name);
    int64_t v = 0;
    a.read(H5::PredType::NATIVE_INT64, &v);
    return v;
  });
}

void write_format(H5::H5File& f, const std::string& format, int version) {
  set_attr(f, "format", format);
  set_attr(f, "format_version", static_cast<int64_t>(version));
}

void check_format(const H5::H5File& f, const std::string& path, const std::string& format,
                  int version) {
  if (!has_attr(f, "format") || !has_attr(f, "format_version"))
    throw std::runtime_error(path + ": not a cslens file (no format attribute); expected " +
                             format + " version " + std::to_string(version));
  std::string found = attr_string(f, "format");
  int64_t v = attr_int(f, "format_version");
  if (found != format || v != version)
    throw std::runtime_error(path + ": expected format " + format + " version " +
                             std::to_string(version) + ", found " + found + " version " +
                             std::to_string(v));
}

std::string shape_str(const Shape& s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

}  // namespace cslens::h5
