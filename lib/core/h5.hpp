// Small helpers over the HDF5 C++ API: typed arrays with shapes, UTF-8 string lists, attributes,
// and the format header (name + version) that every file cslens writes carries.
// Errors throw std::runtime_error naming the file or the dataset path; HDF5's own stack printing
// is switched off so that users see one message.
#pragma once
#include <H5Cpp.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace cslens::h5 {

using Shape = std::vector<hsize_t>;

template <class T> const H5::PredType& native_type();
template <> inline const H5::PredType& native_type<float>() { return H5::PredType::NATIVE_FLOAT; }
template <> inline const H5::PredType& native_type<double>() { return H5::PredType::NATIVE_DOUBLE; }
template <> inline const H5::PredType& native_type<uint8_t>() { return H5::PredType::NATIVE_UINT8; }
template <> inline const H5::PredType& native_type<int32_t>() { return H5::PredType::NATIVE_INT32; }
template <> inline const H5::PredType& native_type<int64_t>() { return H5::PredType::NATIVE_INT64; }

void quiet();                                    // turn off HDF5's automatic error printing
H5::H5File open_read(const std::string& path);   // throws "cannot open <path> as HDF5: ..."
H5::H5File create(const std::string& path);      // truncates
// Closes a file being written, so that an error of the last writes (HDF5 flushes at close; a full
// disk shows here) throws std::runtime_error naming `target` instead of being lost in a destructor.
void close(H5::H5File& f, const std::string& target);

bool exists(const H5::Group& g, const std::string& path);  // link exists (nested paths allowed)
H5::Group require_group(H5::Group& g, const std::string& path);  // creates intermediate groups
// Reading a file's structure; errors throw std::runtime_error, never HDF5's own exceptions: a
// missing object or one of the other kind names the object (the reader adds the file, as for every
// helper here), damage names the file and the object.
H5::Group open_group(const H5::Group& g, const std::string& path);
std::vector<std::string> member_names(const H5::Group& g);  // in HDF5's order (by name)
bool is_string_dataset(const H5::Group& g, const std::string& name);
bool is_uint8_dataset(const H5::Group& g, const std::string& name);

// Arrays: row-major (C order), as numpy/h5py see them. `chunk_rows` > 0 enables gzip level 4
// compression with chunks of that many leading-dimension rows.
template <class T>
void write(H5::Group& g, const std::string& name, const T* data, const Shape& shape,
           hsize_t chunk_rows = 0);
template <class T>
std::vector<T> read(const H5::Group& g, const std::string& name, Shape* shape_out = nullptr);
Shape shape_of(const H5::Group& g, const std::string& name);

// Rows of a large array, for files written and read in pieces (datasets larger than memory): the
// dataset is made by write with data == nullptr (nothing written yet); write_rows and read_rows
// move its rows [row0, row0 + rows), each row the product of shape[1:] elements. Errors throw
// naming the file and the dataset.
template <class T>
void write_rows(H5::Group& g, const std::string& name, hsize_t row0, hsize_t rows, const T* data);
template <class T>
void read_rows(const H5::Group& g, const std::string& name, hsize_t row0, hsize_t rows, T* out);

void write_strings(H5::Group& g, const std::string& name, const std::vector<std::string>& s);
std::vector<std::string> read_strings(const H5::Group& g, const std::string& name);

// Attributes on a group, a file or a dataset (an H5Object).
void set_attr(H5::H5Object& o, const std::string& name, const std::string& value);
void set_attr(H5::H5Object& o, const std::string& name, double value);
void set_attr(H5::H5Object& o, const std::string& name, int64_t value);
inline void set_attr(H5::H5Object& o, const std::string& name, int value) {
  set_attr(o, name, static_cast<int64_t>(value));
}
inline void set_attr(H5::H5Object& o, const std::string& name, const char* value) {
  set_attr(o, name, std::string(value));
}
bool has_attr(const H5::H5Object& o, const std::string& name);
std::string attr_string(const H5::H5Object& o, const std::string& name);
double attr_double(const H5::H5Object& o, const std::string& name);
int64_t attr_int(const H5::H5Object& o, const std::string& name);

// The error a reader of `path` throws for `e`: e's message after the path, unless the message
// begins with it already (damage is named with the file, see above), so the path is said once.
std::runtime_error in_file(const std::string& path, const std::exception& e);

// Format header: root attributes "format" and "format_version".
void write_format(H5::H5File& f, const std::string& format, int version);
// Throws std::runtime_error("<path>: expected format <name> version <v>, found ...") on mismatch.
void check_format(const H5::H5File& f, const std::string& path, const std::string& format,
                  int version);

std::string shape_str(const Shape& s);  // "[36, 144, 48, 64, 3]"

}  // namespace cslens::h5
