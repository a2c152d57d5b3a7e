// An 8-bit RGB colour: the one colour type of cslens, for the render layer's inks and the colours
// by which nn/quality finds objects in frames. c[0], c[1], c[2] are r, g, b.
#pragma once
#include <cstdint>

namespace cslens {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
  constexpr uint8_t operator[](int i) const { return i == 0 ? r : i == 1 ? g : b; }
  constexpr uint8_t& operator[](int i) { return i == 0 ? r : i == 1 ? g : b; }
  constexpr bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
  constexpr bool operator!=(const Rgb& o) const { return !(*this == o); }
};

}  // namespace cslens
