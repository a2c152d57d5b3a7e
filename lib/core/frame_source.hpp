// Frames by sequence, from memory or from dataset files read a sequence at a time, so that the
// CAE can train on and encode datasets larger than memory (nn/trainer.hpp, nn/codec.hpp).
//
// Dimension legend: S = sequences, M = frames in all (the sum of the sequences' lengths), a frame
// is frame_size() bytes (H x W x C, uint8). Frame f of the flat order is frame f - first_frame(s)
// of the sequence s that holds it; the files of a DatasetFrames follow each other in that order.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/h5.hpp"

namespace cslens {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  long sequences() const { return long(first_.size()) - 1; }
  long frames() const { return first_.back(); }
  long first_frame(long s) const { return first_[size_t(s)]; }  // s in [0, S]; first_frame(S) == M
  long length(long s) const { return first_[size_t(s) + 1] - first_[size_t(s)]; }
  long sequence_of(long f) const;                                // the sequence holding frame f
  long frame_size() const { return long(height) * width * channels; }
  // The frames of sequence s, length(s) x frame_size() bytes, into `out`.
  virtual void read(long s, uint8_t* out) const = 0;
  // Frames [f0, f0 + n) of the flat order into `out`.
  void read_frames(long f0, long n, uint8_t* out) const;

  int height = 0, width = 0, channels = 0;

 protected:
  std::vector<long> first_{0};  // (S + 1)
};

// Frames already in memory, (M, H, W, C), cut into sequences of `sequence_length` frames (the last
// one shorter); nothing is copied.
class FramesInMemory : public FrameSource {
 public:
  FramesInMemory(const uint8_t* frames, long M, int H, int W, int C, long sequence_length);
  void read(long s, uint8_t* out) const override;

 private:
  const uint8_t* frames_;
};

// The /images of one or more cslens datasets (uint8 [N, T, H, W, C], chunked by sequence as cslens
// writes them), one after another, opened at once and read a sequence at a time. Throws
// std::runtime_error naming the file when it is not a dataset or its frames differ from the
// first file's in size.
class DatasetFrames : public FrameSource {
 public:
  explicit DatasetFrames(const std::vector<std::string>& paths);
  void read(long s, uint8_t* out) const override;
  const std::vector<std::string>& paths() const { return paths_; }

 private:
  std::vector<std::string> paths_;
  std::vector<H5::H5File> files_;
  std::vector<long> first_sequence_{0};  // (files + 1): the first sequence of each file
};

}  // namespace cslens
