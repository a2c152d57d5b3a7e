// Colour augmentation for CAE training: a hue rotation of the saturated pixels (tools, objects),
// so that the code learns to carry colour as a quantity instead of a lookup of the few colours of
// the training set (the evaluation set's tool and objects have colours never seen in training).
//
// Dimension legend: P = pixels, each (r, g, b) in [0, 1].
//   k = (1, 1, 1) / sqrt(3)  (the grey axis);  R(theta) = cos I + sin [k]x + (1 - cos) k k'
//   s = (max - min) / max     (saturation);    w = clamp((s - 0.25) / 0.2, 0, 1)
//   p' = clamp((1 - w) p + w R(theta) p, 0, 1)
// Greys and the table (s about 0.2) stay as they are; the blend w keeps antialiased edges smooth.
//
// The same blend w marks a frame's tools and objects for the object-weighted loss (loss.hpp):
//   weight(p) = 1 + lambda w(p), written for each of the pixel's three values.
#pragma once

namespace cslens::nn {

void rotate_hue(float* rgb, long pixels, double theta);  // in place, (P, 3)

double saturated_blend(const float* p);  // w(p) in [0, 1] of one pixel (r, g, b)

// weight (P, 3) = 1 + lambda w(p) of the pixels rgb (P, 3)
void object_weights(const float* rgb, long pixels, double lambda, float* weight);

}  // namespace cslens::nn
