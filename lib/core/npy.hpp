// numpy's .npy format, version 1.0 (and reading 2.0/3.0): little-endian, C order.
// Writes uint8, float32, float64; reads any of bool/int/uint/float of 1-8 bytes into double.
// Object arrays ('O'), Fortran order and big-endian data are refused with a message.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace cslens::npy {

struct Array {
  std::string dtype;            // numpy descr as found, e.g. "<f4"
  std::vector<size_t> shape;    // C order
  std::vector<double> values;   // converted to double, row-major
};

void write_u8(const std::string& path, const uint8_t* data, const std::vector<size_t>& shape);
void write_f32(const std::string& path, const float* data, const std::vector<size_t>& shape);
void write_f64(const std::string& path, const double* data, const std::vector<size_t>& shape);

Array read(const std::string& path);  // throws std::runtime_error naming the file and the problem

}  // namespace cslens::npy
