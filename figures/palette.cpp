#include "figures/palette.hpp"

#include <map>
#include <utility>

namespace cslens::figures {

using render::Rgb;
namespace {

// Okabe-Ito: orange, sky blue, bluish green, yellow, blue, vermillion, reddish purple, black.
constexpr Rgb kOrange{230, 159, 0}, kSky{86, 180, 233}, kGreen{0, 158, 115}, kYellow{240, 228, 66},
    kBlue{0, 114, 178}, kVermillion{213, 94, 0}, kPurple{204, 121, 167}, kBlack{0, 0, 0};
// Paul Tol "bright" and "muted" extras for longer label sets.
constexpr Rgb kTolCyan{51, 187, 238}, kTolWine{136, 34, 85}, kTolOlive{153, 153, 51}, kTolIndigo{51, 34, 136},
    kTolTeal{68, 170, 153}, kTolRose{204, 102, 119}, kTolGrey{120, 120, 120}, kTolSand{221, 204, 119},
    kTolPurple{170, 68, 153}, kTolBrown{140, 81, 10}, kTolDarkGreen{17, 119, 51}, kTolDarkBlue{0, 68, 136},
    kTolMagenta{238, 51, 119};

const std::map<std::pair<std::string, std::string>, Rgb>& table() {
  static const std::map<std::pair<std::string, std::string>, Rgb> t{
      {{"action", "pull low"}, kBlue},          {{"action", "pull high"}, kVermillion},
      {{"action", "push low"}, kGreen},         {{"action", "push high"}, kPurple},
      {{"tool", "rake"}, kOrange},              {{"tool", "stick"}, kSky},
      {{"tool", "unknown rake"}, kTolWine},
      // Objects and effects take colours apart from the tools' and actions' (they share charts).
      {{"object", "ball"}, kTolRose},           {{"object", "tall box"}, kTolIndigo},
      {{"object", "short box"}, kTolOlive},     {{"object", "tall cylinder"}, kTolTeal},
      {{"object", "short cylinder"}, kTolSand}, {{"object", "box X"}, kTolPurple},
      {{"object", "box Y"}, kTolBrown},         {{"effect", "slides toward"}, kTolDarkGreen},
      {{"effect", "slides sideways"}, kTolCyan}, {{"effect", "rolls"}, kTolDarkBlue},
      {{"effect", "falls over"}, kTolMagenta},  {{"effect", "does not move"}, kTolGrey},
      {{"experiment", "A_X"}, kBlack},
      {{"experiment", "A_Y"}, kTolIndigo},      {{"experiment", "B_X"}, kTolWine},
      {{"experiment", "B_Y"}, kTolTeal},
  };
  return t;
}

constexpr Rgb kFallback[] = {kBlue, kVermillion, kGreen, kPurple, kOrange, kSky, kTolWine, kTolOlive,
                             kTolIndigo, kTolTeal, kTolRose, kTolCyan};

uint32_t fnv1a(const std::string& s) {  // stable across runs and platforms
  uint32_t h = 2166136261u;
  for (unsigned char c : s) h = (h ^ c) * 16777619u;
  return h;
}

}  // namespace

Rgb colour(const std::string& factor, const std::string& label) {
  auto it = table().find({factor, label});
  if (it != table().end()) return it->second;
  return kFallback[fnv1a(factor + "\x1f" + label) % (sizeof kFallback / sizeof kFallback[0])];
}

Rgb joint_colour(int joint) {
  static constexpr Rgb j[] = {kBlue, kVermillion, kGreen, kOrange, kPurple, kSky};
  return j[((joint % 6) + 6) % 6];
}

std::string marker(const std::string& factor, const std::string& label) {
  static const std::map<std::pair<std::string, std::string>, std::string> m{
      {{"tool", "rake"}, "●"},          {{"tool", "stick"}, "▲"},       {{"tool", "unknown rake"}, "◆"},
      {{"experiment", "A_X"}, "★"},     {{"experiment", "A_Y"}, "✚"},   {{"experiment", "B_X"}, "■"},
      {{"experiment", "B_Y"}, "▼"},
  };
  auto it = m.find({factor, label});
  if (it != m.end()) return it->second;
  static const char* fallback[] = {"●", "▲", "■", "◆", "▼", "★", "✚"};
  return fallback[fnv1a(factor + "\x1f" + label) % 7];
}

}  // namespace cslens::figures
