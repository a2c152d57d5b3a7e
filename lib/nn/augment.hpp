// Colour augmentation for CAE training: a hue rotation of the saturated pixels (tools, objects),
// so that the code learns to carry colour as a quantity instead of a lookup of the few colours of
// the training set (the evaluation set's tool and objects have colours never seen in training).
//
// Dimension legend: P = pixels, each (r, g, b) in [0, 1].
//   k = (1, 1, 1) / sqrt(3)  (the grey axis);  R(theta) = cos I + sin [k]x + (1 - cos) k k'
//   s = (max - min) / max     (saturation);    w = clamp((s - 0.25) / 0.2, 0, 1)
//   p' = clamp((1 - w) p + w R(theta) p, 0, 1)
// Greys and the table (s about 0.2) stay as they are; the blend w keeps antialiased edges smooth.
#pragma once

namespace cslens::nn {

void rotate_hue(float* rgb, long pixels, double theta);  // in place, (P, 3)

}  // namespace cslens::nn
