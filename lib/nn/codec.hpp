// The small API the rest of cslens uses: load a trained CAE, encode frames to features, decode
// features to frames.
//
// Dimension legend: n = frames, (H, W, C) = frame, F = features.
//   encode: frames uint8 (n, H, W, C) -> x = uint8 / 255 -> features float (n, F), tanh outputs
//   decode: features (n, F) -> frames float (n, H, W, C) in [0, 1] (or uint8: round(255 y))
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "nn/checkpoint.hpp"

namespace cslens {
class FrameSource;
}

namespace cslens::nn {

// Throws std::invalid_argument naming `source` and both shapes unless frames (H, W, C) match config.
void check_frame_shape(const CaeConfig& config, int H, int W, int C, const std::string& source);

class CaeCodec {
 public:
  // Throws std::runtime_error naming the file; `conv` chooses the convolutions' kernels.
  static CaeCodec load(const std::string& checkpoint_path, ConvAlgorithm conv = ConvAlgorithm::Auto);
  explicit CaeCodec(CaeCheckpoint ck);

  const CaeConfig& config() const { return ck_.config; }
  const CaeCheckpoint& checkpoint() const { return ck_; }
  int features() const { return ck_.config.features; }
  long frame_size() const { return model_.frame_size(); }  // H*W*C

  std::vector<float> encode(const uint8_t* frames, long n, int threads = 1) const;       // (n, F)
  // Every frame of `src` (M, F), read kEncodeWindow frames at a time (a dataset larger than memory):
  // the same bits as encode() on all frames at once.
  std::vector<float> encode(const FrameSource& src, int threads = 1) const;
  static constexpr long kEncodeWindow = 4096;  // a multiple of encode()'s chunks
  std::vector<float> decode(const float* features, long n, int threads = 1) const;       // (n, H, W, C)
  std::vector<uint8_t> decode_u8(const float* features, long n, int threads = 1) const;  // (n, H, W, C)

 private:
  CaeCheckpoint ck_;
  Cae<float> model_;
};

}  // namespace cslens::nn
