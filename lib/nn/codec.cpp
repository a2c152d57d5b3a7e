#include "nn/codec.hpp"

#include <algorithm>
#include <cmath>

#include "core/frame_source.hpp"
#include "nn/runner.hpp"
#include "nn/trainer.hpp"

namespace cslens::nn {

void check_frame_shape(const CaeConfig& c, int H, int W, int C, const std::string& source) {
  if (H == c.height && W == c.width && C == c.channels) return;
  throw std::invalid_argument(source + ": frames are " + std::to_string(H) + "x" + std::to_string(W) + "x" +
                              std::to_string(C) + " (H x W x C), the CAE expects " + std::to_string(c.height) + "x" +
                              std::to_string(c.width) + "x" + std::to_string(c.channels));
}

CaeCodec CaeCodec::load(const std::string& path, ConvAlgorithm conv) {
  CaeCheckpoint ck = load_checkpoint(path);
  ck.config.conv = conv;
  return CaeCodec(std::move(ck));
}

namespace {
// Inference runs the FP32 reference products on the stored FP32 weights, whatever precision trained
// them (train-cae --precision): features and decoded frames do not depend on how the CAE was trained.
CaeCheckpoint in_fp32(CaeCheckpoint ck) {
  ck.config.precision = Precision::Fp32;
  return ck;
}
}  // namespace

CaeCodec::CaeCodec(CaeCheckpoint ck) : ck_(in_fp32(std::move(ck))), model_(ck_.config) {
  if (long(ck_.params.size()) != model_.num_params())
    throw std::invalid_argument("CaeCodec: checkpoint has " + std::to_string(ck_.params.size()) +
                                " parameters, its architecture needs " + std::to_string(model_.num_params()));
}

std::vector<float> CaeCodec::encode(const uint8_t* frames, long n, int threads) const {
  const long fs = frame_size(), chunk = 1024;
  std::vector<float> out(size_t(n) * features());
  std::vector<float> x;  // (chunk, H, W, C)
  CaeRunner<float> runner(model_, threads);
  for (long i = 0; i < n; i += chunk) {  // convert in chunks to bound memory
    const long b = std::min(chunk, n - i);
    x.resize(size_t(b) * fs);
    frames_to_float(frames + i * fs, b * fs, x.data());
    runner.encode(ck_.params.data(), x.data(), b, out.data() + i * features());
  }
  return out;
}

std::vector<float> CaeCodec::encode(const FrameSource& src, int threads) const {
  check_frame_shape(ck_.config, src.height, src.width, src.channels, "the frames to encode");
  const long M = src.frames();
  std::vector<float> out(size_t(M) * features());
  std::vector<uint8_t> window;  // (kEncodeWindow, H, W, C)
  for (long f = 0; f < M; f += kEncodeWindow) {
    const long n = std::min(kEncodeWindow, M - f);
    window.resize(size_t(n) * frame_size());
    src.read_frames(f, n, window.data());
    const std::vector<float> part = encode(window.data(), n, threads);
    std::copy(part.begin(), part.end(), out.begin() + f * features());
  }
  return out;
}

std::vector<float> CaeCodec::decode(const float* features, long n, int threads) const {
  std::vector<float> out(size_t(n) * frame_size());
  CaeRunner<float> runner(model_, threads);
  runner.decode(ck_.params.data(), features, n, out.data());
  return out;
}

std::vector<uint8_t> CaeCodec::decode_u8(const float* features, long n, int threads) const {
  // 512 frames at a time into one float buffer (18 MB), so that the floats of every frame (four
  // times the bytes) are never held, zeroed and faulted in at once; each frame is decoded on its own
  // (runner.hpp), so the frames do not depend on the chunk.
  constexpr long kChunk = 512;
  const long fs = frame_size(), F = config().features;
  std::vector<uint8_t> out(size_t(n) * fs);
  std::vector<float> y(size_t(std::min(n, kChunk)) * fs);
  CaeRunner<float> runner(model_, threads);
  for (long i0 = 0; i0 < n; i0 += kChunk) {
    const long m = std::min(kChunk, n - i0);
    runner.decode(ck_.params.data(), features + i0 * F, m, y.data());
    uint8_t* o = out.data() + i0 * fs;
    for (long i = 0; i < m * fs; ++i) o[i] = uint8_t(std::lround(std::clamp(y[size_t(i)], 0.0f, 1.0f) * 255.0f));  // round(255 y)
  }
  return out;
}

}  // namespace cslens::nn
