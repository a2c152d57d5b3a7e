// The four kinds of evidence a recognised sequence gives about what was detected, each read on its
// own (the verdict then combines them, verdict.hpp). Every threshold is stated here, fixed in
// advance or taken from the world's own effect classifier (world/effects.hpp); none is fitted.
//
// Dimension legend: N = trained sequences, M = recognised ones, Cs = slow context size,
//                   T = steps, H x W x 3 = frame, J = 6 arm joints.
//
// Factors: "tool" (a trained tool), "object_class" (rule.hpp), "action" (a trained action),
//          "effect" (the world's effect labels).
//   latent     where Cs(0) lands among the trained Cs(0): the nearest trained task's label, decided
//              when the nearest trained task with another label of that factor is at least
//              kLatentMargin times as far and harmonic label propagation (analysis/harmonic.hpp)
//              over the trained and recognised points gives the same label the most mass.
//   images     the decoded predicted frames: pixels are classified by chromaticity among the
//              world's colours (nn/quality.hpp, tolerance 0.05); the tool is the trained tool (an
//              unknown tool counts as the trained tool of its shape) seen in at least a tenth of the
//              predicted frames with at least twice the pixels of the other tools; the object is the
//              object colour with most pixels (at least 3, twice any other) in the last frame, its
//              class that object's; its motion is its centroid in the last frame against the first
//              predicted frame that shows it, both lifted onto the plane of the object's centre with
//              the camera model, classified as the world classifies an effect: under 1 cm, or under
//              kPixelFloor pixels of the table (the decoded frames' own centroid tolerance), "does not
//              move", a ball that moved "rolls", else "slides toward" when -dx >= |dy|, else "slides
//              sideways". Images do not show a tilt, so "falls over" is never read from them.
//   motion     the generated joint angles through the arm's forward kinematics: the stroke is the
//              run of steps with the grip within stroke_band() of its lowest height that travels
//              farthest (the band is half the smallest gap between the actions' hand heights, so a
//              stroke at one height never reaches into another's: 5 cm in the default world); a stroke
//              drawing the grip back (-dx >= |dy|) is a pull, one sweeping sideways (|dy| > |dx|) a
//              push, one of under kMinStroke an undecided motion; its height (median over the stroke,
//              above the table) picks the action of that kind with the nearest hand height.
//   execution  the effect the physics produced when the generated motion was played with the real
//              unknown tool (cslens execute). It can test a detection only when the detected tool is
//              the tool in the hand (the trained tool of its shape); otherwise it is "not testable".
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/types.hpp"
#include "core/dataset.hpp"
#include "world/config.hpp"
#include "world/robot.hpp"

namespace cslens::verdict {

inline constexpr double kLatentMargin = 1.25;
inline constexpr double kToolPixelRatio = 2.0;
inline constexpr int kMinPixels = 3;            // as cslens decode --min-pixels
inline constexpr double kPixelFloor = 2.0;      // px: the decoded final frames' centroid tolerance (bench/RESULTS.md)
inline constexpr double kStrokeBand = 0.02;     // m, when the world has a single hand height
inline constexpr double kMinStroke = 0.05;      // m of horizontal travel
inline const std::vector<std::string> kFactors = {"tool", "object_class", "action", "effect"};

struct Reading {
  std::string label;     // "" when nothing was read
  bool decided = false;
  std::string why;       // why undecided, or what was seen
};

struct Evidence {
  std::string kind;                        // latent | images | motion | execution
  bool available = true;                   // false: its input is missing (why in `missing`)
  std::string missing;
  std::map<std::string, Reading> factors;  // only the factors this kind can see
  nlohmann::json detail = nlohmann::json::object();
};

// The trained latent space with its labels (object classes derived with rule.hpp).
struct LatentSpace {
  analysis::Points trained;                 // (N, Cs)
  Labels labels;                            // (N)
  std::vector<std::string> object_class;    // (N)
  double spacing = 1;                       // median nearest-neighbour distance of the trained points
  const std::vector<std::string>& column(const std::string& factor) const;
};
LatentSpace make_latent_space(const analysis::Points& trained, const Labels& labels, const world::WorldConfig& c);

// One Evidence per row of q (M, Cs).
std::vector<Evidence> latent_evidence(const LatentSpace& s, const analysis::Points& q);

// frames: (T, H, W, 3) predicted frames; t = 0 is the given initial state and is not read.
Evidence image_evidence(const world::WorldConfig& c, const uint8_t* frames, int T, int H, int W);

// joints: (T, J) radians.
Evidence motion_evidence(const world::WorldConfig& c, const world::Robot& robot, const float* joints, int T);

// effect: what execution produced (nullopt with `missing` when not executed); in_hand: the
// trained tool like the one held; detected_tool: the combined tool detection.
Evidence execution_evidence(const std::optional<std::string>& effect, const std::string& missing,
                            const std::string& in_hand, const std::string& detected_tool);

// Half the smallest gap between two of the world's hand heights (kStrokeBand if there is one height).
double stroke_band(const world::WorldConfig& c);

// The world's effect label from an object's displacement on the table (m; dx < 0 toward the robot).
std::string effect_from_displacement(double dx, double dy, bool sphere);

}  // namespace cslens::verdict
