// Synthetic frames for the CAE tests: coloured rectangles and discs that move over a background,
// written as a cslens-dataset with core write_dataset.
#pragma once
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/dataset.hpp"

namespace cslens::nntest {

// N sequences x T steps of H x W x 3 frames: a disc drifting right and a rectangle drifting down,
// colours and starting points depending on the sequence.
inline const char* const kObjects[4] = {"ball", "tall box", "short box", "tall cylinder"};  // disc colours

inline Dataset synthetic_dataset(int N, int T, int H, int W) {
  Dataset d;
  d.N = N; d.T = T; d.H = H; d.W = W; d.C = 3; d.D = 6;
  d.images.assign(size_t(N) * T * H * W * 3, 0);
  d.joints.assign(size_t(N) * T * 6, 0.f);
  d.object_pose.assign(size_t(N) * T * 7, 0.f);
  const uint8_t palette[4][3] = {{230, 40, 40}, {40, 180, 60}, {240, 220, 30}, {150, 50, 190}};
  for (int n = 0; n < N; ++n)
    for (int t = 0; t < T; ++t) {
      uint8_t* f = d.frame(n, t);
      const double cx = 0.2 * W + 0.6 * W * t / std::max(1, T - 1), cy = 0.3 * H + 0.1 * H * (n % 3);
      const double r = 0.12 * std::min(H, W);
      const int rx = int(0.6 * W) - (n % 2) * 3, ry = int(0.1 * H + 0.5 * H * t / std::max(1, T - 1));
      for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
          uint8_t* p = f + (size_t(y) * W + x) * 3;
          p[0] = 200; p[1] = 190; p[2] = 160;  // table
          if (x >= rx && x < rx + W / 8 && y >= ry && y < ry + H / 6)
            for (int c = 0; c < 3; ++c) p[c] = palette[(n + 1) % 4][c];
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
            for (int c = 0; c < 3; ++c) p[c] = palette[n % 4][c];
        }
      for (int j = 0; j < 6; ++j) d.joints[(size_t(n) * T + t) * 6 + j] = float(0.1 * j + 0.01 * t - 0.05 * n);
    }
  for (int n = 0; n < N; ++n) {
    d.labels.tool.push_back(n % 2 ? "rake" : "stick");
    d.labels.object.push_back(kObjects[n % 4]);
    d.labels.action.push_back("pull low");
    d.labels.effect.push_back("rolls");
    d.labels.name.push_back("seq" + std::to_string(n));
  }
  // The world's default config with this set's colours (rgb in [0, 1]), which `cslens decode` reads
  // through the world's parser.
  std::ifstream in(std::string(CSLENS_SOURCE_DIR) + "/world/default_config.json");
  nlohmann::json cfg = nlohmann::json::parse(in);
  cfg["table"]["rgb"] = {0.784, 0.745, 0.627};
  for (auto& t : cfg["tools"]) t["rgb"] = {0.0, 0.0, 0.0};  // no tool is drawn: black, far from every colour here
  for (auto& o : cfg["objects"])
    for (int k = 0; k < 4; ++k)
      if (o["name"] == kObjects[k]) o["rgb"] = {palette[k][0] / 255.0, palette[k][1] / 255.0, palette[k][2] / 255.0};
  d.config_json = cfg.dump();
  return d;
}

}  // namespace cslens::nntest
