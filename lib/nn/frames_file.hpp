// The frames file of `cslens decode --out` (HDF5, format "cslens-frames" version 1): the CAE's
// reconstructions, one home for its writing and reading.
//   /images uint8 [N, T, H, W, C]   (gzip, a chunk per sequence)
//   root attributes cae (the checkpoint), source (the features or dataset decoded)
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace cslens::nn {

inline constexpr const char* kFramesFormat = "cslens-frames";
inline constexpr int kFramesVersion = 1;

struct FramesFile {
  int N = 0, T = 0, H = 0, W = 0, C = 3;
  std::vector<uint8_t> images;  // (N, T, H, W, C)
  std::string cae, source;
};

void write_frames(const std::string& path, const FramesFile& f);  // atomic
FramesFile read_frames(const std::string& path);  // throws std::runtime_error naming the file and field

}  // namespace cslens::nn
