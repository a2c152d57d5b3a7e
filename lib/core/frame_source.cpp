#include "core/frame_source.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "core/dataset.hpp"

namespace cslens {

long FrameSource::sequence_of(long f) const {
  if (f < 0 || f >= frames()) throw std::out_of_range("frame " + std::to_string(f) + " of " + std::to_string(frames()));
  return long(std::upper_bound(first_.begin(), first_.end(), f) - first_.begin()) - 1;
}

void FrameSource::read_frames(long f0, long n, uint8_t* out) const {
  if (n <= 0) return;
  if (f0 < 0 || f0 + n > frames())
    throw std::out_of_range("frames " + std::to_string(f0) + " to " + std::to_string(f0 + n) + " of " +
                            std::to_string(frames()));
  const size_t fs = size_t(frame_size());
  std::vector<uint8_t> seq;
  for (long s = sequence_of(f0); n > 0; ++s) {
    const long skip = f0 - first_frame(s), take = std::min(n, length(s) - skip);
    if (skip == 0 && take == length(s)) {
      read(s, out);
    } else {  // a sequence cut by the range: read it whole, keep the part
      seq.resize(size_t(length(s)) * fs);
      read(s, seq.data());
      std::memcpy(out, seq.data() + size_t(skip) * fs, size_t(take) * fs);
    }
    out += size_t(take) * fs;
    f0 += take;
    n -= take;
  }
}

FramesInMemory::FramesInMemory(const uint8_t* frames, long M, int H, int W, int C, long sequence_length)
    : frames_(frames) {
  if (M < 0 || H < 1 || W < 1 || C < 1 || sequence_length < 1)
    throw std::invalid_argument("FramesInMemory: needs M >= 0, a frame size and a sequence length");
  height = H, width = W, channels = C;
  for (long f = sequence_length; f < M; f += sequence_length) first_.push_back(f);
  if (M > 0) first_.push_back(M);
}

void FramesInMemory::read(long s, uint8_t* out) const {
  std::memcpy(out, frames_ + size_t(first_frame(s)) * size_t(frame_size()), size_t(length(s)) * size_t(frame_size()));
}

DatasetFrames::DatasetFrames(const std::vector<std::string>& paths) : paths_(paths) {
  if (paths.empty()) throw std::invalid_argument("DatasetFrames: no dataset given");
  for (const std::string& path : paths) {
    H5::H5File f = h5::open_read(path);
    const h5::Shape s = dataset_frames_shape(f, path);  // only the frames: the rest of the file is not read
    const int N = int(s[0]), T = int(s[1]), H = int(s[2]), W = int(s[3]), C = int(s[4]);
    if (files_.empty()) {
      height = H, width = W, channels = C;
    } else if (H != height || W != width || C != channels) {
      throw std::runtime_error(path + ": frames are " + std::to_string(H) + "x" + std::to_string(W) + "x" +
                               std::to_string(C) + ", those of " + paths[0] + " are " + std::to_string(height) +
                               "x" + std::to_string(width) + "x" + std::to_string(channels));
    }
    files_.push_back(f);
    for (int n = 0; n < N; ++n) first_.push_back(first_.back() + T);
    first_sequence_.push_back(first_sequence_.back() + N);
  }
}

void DatasetFrames::read(long s, uint8_t* out) const {
  const size_t k = size_t(std::upper_bound(first_sequence_.begin(), first_sequence_.end(), s) - first_sequence_.begin()) - 1;
  try {
    h5::read_rows(files_[k], "images", hsize_t(s - first_sequence_[k]), 1, out);
  } catch (const std::exception& e) {
    throw h5::in_file(paths_[k], e);
  }
}

}  // namespace cslens
