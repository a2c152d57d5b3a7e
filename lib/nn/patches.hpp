// Patch geometry and the im2col / col2im pair that turn convolution into one GEMM.
//
// Dimension legend:  B = images in the batch, H x W x C = an image (channels last, as the dataset),
//                    k = kernel side, s = stride, p = zero padding, Ho x Wo = patch grid,
//                    K = k * k * C = values in one patch, P = Ho * Wo = patches per image.
// Layout: an image batch is a contiguous (B, H, W, C) array; seen as a column-major Eigen matrix it
// is [C, B*H*W], one column per pixel. The patch matrix is column-major [K, B*P]: column
// (b*Ho + oh)*Wo + ow holds the patch whose top-left input pixel is (oh*s - p, ow*s - p), its rows
// ordered (i, j, c) with i the kernel row, j the kernel column, c the channel; pixels outside the
// image are zero.
#pragma once
#include <string>

namespace cslens::nn {

struct PatchGeometry {
  int height = 0, width = 0, channels = 0;  // the image (H, W, C)
  int kernel = 1, stride = 1, padding = 0;  // k, s, p

  // Ho = floor((H + 2p - k) / s) + 1, Wo likewise
  int out_height() const { return (height + 2 * padding - kernel) / stride + 1; }
  int out_width() const { return (width + 2 * padding - kernel) / stride + 1; }
  long patch_size() const { return long(kernel) * kernel * channels; }        // K
  long patches() const { return long(out_height()) * out_width(); }           // P
  long image_size() const { return long(height) * width * channels; }         // H*W*C
  void validate(const std::string& who) const;  // throws std::invalid_argument naming the field
};

// Images per chunk for layers that run im2col + GEMM a few images at a time, so that the patch
// matrix of a chunk (values_per_image each) stays in the core's cache: about 64K values, at least 1.
int images_per_chunk(long values_per_image, int batch);

// cols (K, B*P) = patches of x (B, H, W, C); every entry of cols is written.
template <class Scalar>
void im2col(const PatchGeometry& g, int batch, const Scalar* x, Scalar* cols);

// x (B, H, W, C) += scatter of cols (K, B*P): the adjoint of im2col. x is NOT cleared first.
template <class Scalar>
void col2im(const PatchGeometry& g, int batch, const Scalar* cols, Scalar* x);

// The same two maps written as plain index loops: the test reference for the fast pair.
template <class Scalar>
void im2col_naive(const PatchGeometry& g, int batch, const Scalar* x, Scalar* cols);
template <class Scalar>
void col2im_naive(const PatchGeometry& g, int batch, const Scalar* cols, Scalar* x);

}  // namespace cslens::nn
