// Reconstruction quality: PSNR, and whether the object survives compression (its pixel centroid,
// found by colour, in the original and in the reconstruction).
//
// Dimension legend: n = frames, (H, W, 3) = frame, RGB uint8.
//   MSE  = mean over all values of ((a - b) / 255)^2        PSNR = 10 log10(1 / MSE) dB
//   a pixel "has colour c" when max over channels |pixel - c| <= tolerance
//   centroid = mean (x, y) of those pixels (x = column, y = row, pixel centres at integers)
// Rendered objects are shaded, so the scene's objects are found by chromaticity instead:
//   chroma(p) = p / (r + g + b); a pixel belongs to palette entry k when chroma(p) is nearer to
//   chroma(palette[k]) than to any other entry (max-norm), within `chroma_tolerance`, and its
//   brightness r + g + b is at least `min_brightness` times that of palette[k].
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/rgb.hpp"

namespace cslens::nn {

double mse_u8(const uint8_t* a, const uint8_t* b, long count);  // frames scaled to [0, 1]
double psnr_from_mse(double mse);                               // +inf when mse == 0

struct Centroid {
  long pixels = 0;   // matching pixels
  double x = 0, y = 0;
};

using cslens::Rgb;
Centroid colour_centroid(const uint8_t* frame, int H, int W, Rgb colour, int tolerance);
Centroid palette_centroid(const uint8_t* frame, int H, int W, const std::vector<Rgb>& palette, int target,
                          double chroma_tolerance = 0.05, double min_brightness = 0.3);
// Every entry's centroid from one pass over the frame: entry k of the result is palette_centroid(..., k, ...).
std::vector<Centroid> palette_centroids(const uint8_t* frame, int H, int W, const std::vector<Rgb>& palette,
                                        double chroma_tolerance = 0.05, double min_brightness = 0.3);

// Whether the object moved between pairs of frames: for k < K, the distance (px) between the
// centroids of scenes[k]'s entry 2 (the object) in recorded + k and in other + k (frames
// (K, H, W, 3)); NaN where the recorded frame shows fewer than min_pixels of it, +inf where the other
// frame lost it. With colour_from (K, H, W, 3) the object is looked for in `other` by the colour it
// has in colour_from around the recorded centroid (the mean within 1.5 px) instead of its true
// colour: a decoder that shifts an object's hue then no longer makes it "lost", and what remains is
// the position error.
std::vector<double> object_centroid_shifts(const uint8_t* recorded, const uint8_t* other, int K, int H, int W,
                                           const std::vector<std::vector<Rgb>>& scenes, long min_pixels,
                                           const uint8_t* colour_from = nullptr);

// Median of v (copied); NaN for an empty vector.
double median(std::vector<double> v);

}  // namespace cslens::nn
