// Human-like demonstrations of multi-stroke 3-D hand gestures, for the example skills and for
// simulated operators.
//
// A Gesture is a start point and a list of strokes, each ending at a waypoint after a nominal
// duration (assets/gestures/<name>.json; README "Learning from demonstrations"). Positions are in
// metres in the Falcon workspace frame (CHAI3D convention: x toward the user, y to the right, z up,
// origin at the workspace centre); the workspace is about a 0.1 m cube, so waypoints stay within
// +-0.04 m on every axis.
//
// Performing a gesture draws one concrete GesturePath from a seed:
//   - each stroke is a minimum-jerk movement (Flash & Hogan 1985: 10 s^3 - 15 s^4 + 6 s^5), the
//     standard model of a point-to-point human reach: bell-shaped speed, zero velocity and
//     acceleration at both ends
//   - strokes bow sideways a little (hands do not move on rulers)
//   - between demos the whole gesture shifts (offset), grows or shrinks (scale), speeds up or
//     slows down (tempo); each waypoint and stroke duration also varies on its own
//   - the hand rests before the first stroke, dwells at every turn and rests after the last
//   - physiological tremor: a sum of sinusoids at 8-12 Hz with sub-millimetre amplitude
// Random draws are normal, truncated at 2.5 standard deviations, and the path is clamped to the
// +-0.04 m workspace box. The generator is deterministic: the same gesture, variability and seed
// give the same path on every platform (own mt19937_64-based draws, no std::*_distribution).
//
// A scripted expert can follow GesturePath::PositionAt / VelocityAt at 1 kHz (both are
// allocation-free), or take a sampled Performance.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/demo_set.h"

namespace hst::core {

// half the edge of the box every waypoint and performed position stays in, metres
constexpr double kGestureWorkspaceHalfWidth_m = 0.04;

// clang-format off
struct GestureStroke {
  std::string name;                    // what the hand does, e.g. "pull left"
  Eigen::Vector3d to_m;                // waypoint the stroke ends at, workspace frame, m
  double duration_s = 1.0;             // nominal duration of the movement, s
};

struct Gesture {
  std::string name;                    // e.g. "pull-left-right-forward"
  std::string description;             // one sentence for people
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();  // where the hand rests before the first stroke, m
  std::vector<GestureStroke> strokes;  // performed in order                                 (>= 1)
  double dwell_s = 0.15;               // nominal pause at each turn between strokes, s
  double rest_before_s = 0.3;          // nominal rest before the first stroke, s
  double rest_after_s = 0.3;           // nominal rest after the last stroke, s

  double NominalDuration_s() const;    // rests + strokes + dwells
};

// how much one performance differs from the nominal gesture and from the other performances;
// standard deviations unless said otherwise. The defaults are a careful expert.
struct HumanVariability {
  double offset_sd_m = 0.002;          // shift of the whole gesture, per axis, m
  double scale_sd = 0.05;              // relative size of the whole gesture about its start
  double waypoint_sd_m = 0.0015;       // scatter of each waypoint, per axis, m
  double tempo_sd = 0.06;              // relative speed of the whole performance
  double stroke_time_sd = 0.08;        // relative duration of each stroke on its own
  double pause_sd = 0.3;               // relative length of each rest and dwell
  double bow_sd = 0.04;                // sideways bow at mid-stroke, fraction of the stroke length
  double tremor_m = 0.0002;            // peak tremor amplitude per axis, m (0 = none)
  double tremor_min_Hz = 8.0;          // tremor frequency band, Hz
  double tremor_max_Hz = 12.0;

  static HumanVariability None();      // the nominal gesture, exactly
  HumanVariability Scaled(double factor) const;  // every spread times factor (a novice: 2-3)
};

// one stroke of a concrete performance
struct PlannedStroke {
  double start_s = 0.0;                // when the movement begins, s from the path's start
  double duration_s = 1.0;             // how long it moves, s
  Eigen::Vector3d from_m;              // start point, m
  Eigen::Vector3d to_m;                // end point, m
  Eigen::Vector3d bow_m;               // sideways displacement at mid-stroke, m (perpendicular)
};

// one sinusoid of the tremor on one axis
struct TremorComponent {
  int axis = 0;                        // 0 x, 1 y, 2 z
  double amplitude_m = 0.0;            // m
  double frequency_Hz = 10.0;          // Hz
  double phase_rad = 0.0;              // rad
};

// a sampled performance: positions at uniformly spaced times from 0
struct Performance {
  Eigen::VectorXd t_s;                 // sample times, s, from 0, strictly increasing      (T)
  Eigen::MatrixXd p_m;                 // positions, workspace frame, m                     (T x 3)
};

// one concrete performance of a gesture, continuous in time
struct GesturePath {
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();  // rest position before the first stroke, m
  std::vector<PlannedStroke> strokes;  // in time order, not overlapping
  std::vector<TremorComponent> tremor; // added on top of the movement
  double duration_s = 0.0;             // total length including the final rest, s

  // position at time t (clamped to [0, duration_s]), m; allocation-free
  Eigen::Vector3d PositionAt(double t_s) const;
  // velocity at time t, m/s (zero outside [0, duration_s]); allocation-free
  Eigen::Vector3d VelocityAt(double t_s) const;
  // samples at times k / rate_Hz for k = 0, 1, ... while k / rate_Hz <= duration_s
  Performance Sample(double rate_Hz) const;
};
// clang-format on

// read and validate a gesture definition; throws InputError naming the file and the JSON path
Gesture LoadGesture(const std::string& path);
Gesture ParseGesture(std::string_view json_text, const std::string& source_name);
// the JSON text of a gesture (what LoadGesture reads)
std::string GestureToJson(const Gesture& gesture);

// draw one performance; the same arguments always give the same path
GesturePath PlanPerformance(const Gesture& gesture, const HumanVariability& variability, std::uint64_t seed);
// draw and sample one performance at rate_Hz
Performance Perform(const Gesture& gesture, const HumanVariability& variability, std::uint64_t seed,
                    double rate_Hz);

// the seed of demo m (0-based) of a set drawn with `seed`; demo m does not depend on how many
// demos are drawn
std::uint64_t DemoSeed(std::uint64_t seed, int m);
// `count` performances as a demonstration set: input "t" (s), channels "x", "y", "z" (m)
DemoSet PerformDemos(const Gesture& gesture, int count, std::uint64_t seed, const HumanVariability& variability,
                     double rate_Hz);

}  // namespace hst::core
