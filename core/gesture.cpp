#include "core/gesture.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_detail.h"

namespace hst::core {

namespace {

using detail::At;
using detail::Json;

constexpr double kTruncateSd = 2.5;      // normal draws are cut here
constexpr double kMinPause_s = 0.02;     // rests and dwells never vanish entirely
constexpr double kMinStrokeFraction = 0.5;  // a stroke takes at least half its nominal time

//---------------- deterministic draws ----------------

// mt19937_64's output sequence is fixed by the standard; the distributions are not, so the
// conversions to uniform and normal numbers are written out here
class Draws {
 public:
  explicit Draws(std::uint64_t seed) : engine_(seed) {}

  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // standard normal by Box-Muller, truncated at +-kTruncateSd
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    return std::clamp(z, -kTruncateSd, kTruncateSd);
  }
  Eigen::Vector3d Normal3() {
    const double a = Normal(), b = Normal(), c = Normal();
    return {a, b, c};
  }

 private:
  std::mt19937_64 engine_;
};

// splitmix64 finaliser: spreads nearby seeds far apart
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

Eigen::Vector3d ClampToWorkspace(const Eigen::Vector3d& p) {
  return p.cwiseMax(-kGestureWorkspaceHalfWidth_m).cwiseMin(kGestureWorkspaceHalfWidth_m);
}

// minimum-jerk progress and its derivative with respect to the normalised time tau in [0, 1]
double MinJerk(double tau) { return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau)); }
double MinJerkRate(double tau) { return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau); }

//---------------- JSON ----------------

Eigen::Vector3d ReadPoint(const detail::JsonReader& r, const Json& v, const std::string& path) {
  const Eigen::VectorXd p = r.Vector(v, path, 3);
  if ((p.array().abs() > kGestureWorkspaceHalfWidth_m).any())
    r.Fail(path, "outside the Falcon workspace: every coordinate must be within +-0.04 m");
  return p;
}

double ReadSeconds(const detail::JsonReader& r, const Json& v, const std::string& path, double min, double max) {
  const double s = r.Number(v, path);
  if (s < min || s > max)
    r.Fail(path, "must be between " + std::to_string(min) + " and " + std::to_string(max) + " seconds");
  return s;
}

}  // namespace

//---------------- gesture ----------------

double Gesture::NominalDuration_s() const {
  double total = rest_before_s + rest_after_s;
  for (const GestureStroke& s : strokes) total += s.duration_s;
  if (!strokes.empty()) total += dwell_s * static_cast<double>(strokes.size() - 1);
  return total;
}

HumanVariability HumanVariability::None() {
  HumanVariability v;
  v.offset_sd_m = v.scale_sd = v.waypoint_sd_m = v.tempo_sd = v.stroke_time_sd = v.pause_sd = v.bow_sd = 0.0;
  v.tremor_m = 0.0;
  return v;
}

HumanVariability HumanVariability::Scaled(double factor) const {
  HumanVariability v = *this;
  for (double* x : {&v.offset_sd_m, &v.scale_sd, &v.waypoint_sd_m, &v.tempo_sd, &v.stroke_time_sd, &v.pause_sd,
                    &v.bow_sd, &v.tremor_m})
    *x *= factor;
  return v;
}

Gesture ParseGesture(std::string_view json_text, const std::string& source_name) {
  const detail::JsonReader r{source_name};
  const Json doc = r.Parse(json_text);
  r.Object(doc, "");
  r.OnlyKeys(doc,
             {"schema_version", "name", "description", "frame", "start_m", "dwell_s", "rest_before_s", "rest_after_s",
              "strokes"},
             "");
  if (const Json* v = r.Optional(doc, "schema_version")) {
    if (r.Integer(*v, "schema_version", 1, 1000) != 1) r.Fail("schema_version", "this program reads version 1");
  }
  Gesture g;
  g.name = r.String(r.Member(doc, "name", ""), "name");
  if (g.name.empty()) r.Fail("name", "must not be empty");
  if (const Json* v = r.Optional(doc, "description")) g.description = r.String(*v, "description");
  if (const Json* v = r.Optional(doc, "frame")) r.String(*v, "frame");  // documentation for people
  g.start_m = ReadPoint(r, r.Member(doc, "start_m", ""), "start_m");
  if (const Json* v = r.Optional(doc, "dwell_s")) g.dwell_s = ReadSeconds(r, *v, "dwell_s", 0.0, 10.0);
  if (const Json* v = r.Optional(doc, "rest_before_s")) g.rest_before_s = ReadSeconds(r, *v, "rest_before_s", 0.0, 10.0);
  if (const Json* v = r.Optional(doc, "rest_after_s")) g.rest_after_s = ReadSeconds(r, *v, "rest_after_s", 0.0, 10.0);

  const Json& strokes = r.Array(r.Member(doc, "strokes", ""), "strokes");
  if (strokes.empty()) r.Fail("strokes", "a gesture needs at least one stroke");
  if (strokes.size() > 1000) r.Fail("strokes", "more than 1000 strokes");
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const std::string path = At("strokes", static_cast<long>(i));
    const Json& s = r.Object(strokes[i], path);
    r.OnlyKeys(s, {"name", "to_m", "duration_s"}, path);
    GestureStroke stroke;
    if (const Json* v = r.Optional(s, "name")) stroke.name = r.String(*v, At(path, "name"));
    stroke.to_m = ReadPoint(r, r.Member(s, "to_m", path), At(path, "to_m"));
    stroke.duration_s = ReadSeconds(r, r.Member(s, "duration_s", path), At(path, "duration_s"), 0.05, 60.0);
    const Eigen::Vector3d from = g.strokes.empty() ? g.start_m : g.strokes.back().to_m;
    if ((stroke.to_m - from).norm() < 1e-4) r.Fail(At(path, "to_m"), "the stroke does not move (less than 0.1 mm)");
    g.strokes.push_back(stroke);
  }
  return g;
}

Gesture LoadGesture(const std::string& path) { return ParseGesture(ReadFileLimited(path, 1u << 20), path); }

std::string GestureToJson(const Gesture& gesture) {
  const auto point = [](const Eigen::Vector3d& p) { return Json::array({p.x(), p.y(), p.z()}); };
  Json doc = Json::object();
  doc["schema_version"] = 1;
  doc["name"] = gesture.name;
  doc["description"] = gesture.description;
  doc["frame"] = "Falcon workspace (CHAI3D): x toward the user, y right, z up, origin at the centre, metres";
  doc["start_m"] = point(gesture.start_m);
  doc["rest_before_s"] = gesture.rest_before_s;
  doc["dwell_s"] = gesture.dwell_s;
  doc["rest_after_s"] = gesture.rest_after_s;
  Json strokes = Json::array();
  for (const GestureStroke& s : gesture.strokes)
    strokes.push_back({{"name", s.name}, {"to_m", point(s.to_m)}, {"duration_s", s.duration_s}});
  doc["strokes"] = strokes;
  return doc.dump(2) + "\n";
}

//---------------- performing ----------------

GesturePath PlanPerformance(const Gesture& gesture, const HumanVariability& v, std::uint64_t seed) {
  HST_ASSERT(!gesture.strokes.empty() && "a gesture has at least one stroke");
  Draws draw(Mix(seed));

  // whole-performance factors first, so each stroke's own draws do not shift them
  const Eigen::Vector3d offset = v.offset_sd_m * draw.Normal3();
  const double scale = std::max(0.5, 1.0 + v.scale_sd * draw.Normal());
  const double tempo = std::max(0.5, 1.0 + v.tempo_sd * draw.Normal());  // > 1 is slower
  const auto pause = [&](double nominal) { return std::max(kMinPause_s, nominal * tempo * (1.0 + v.pause_sd * draw.Normal())); };

  GesturePath path;
  const Eigen::Vector3d anchor = gesture.start_m;  // the gesture grows about its start
  const auto place = [&](const Eigen::Vector3d& p) {
    return ClampToWorkspace(anchor + scale * (p - anchor) + offset + v.waypoint_sd_m * draw.Normal3());
  };
  path.start_m = ClampToWorkspace(anchor + offset);
  double t = pause(gesture.rest_before_s);
  Eigen::Vector3d from = path.start_m;
  for (std::size_t i = 0; i < gesture.strokes.size(); ++i) {
    const GestureStroke& nominal = gesture.strokes[i];
    if (i > 0) t += pause(gesture.dwell_s);
    PlannedStroke s;
    s.start_s = t;
    s.duration_s = nominal.duration_s * tempo * std::max(kMinStrokeFraction, 1.0 + v.stroke_time_sd * draw.Normal());
    s.from_m = from;
    s.to_m = place(nominal.to_m);
    // bow: a random direction perpendicular to the stroke, size relative to its length
    const Eigen::Vector3d along = s.to_m - s.from_m;
    Eigen::Vector3d side = draw.Normal3();
    const double length = along.norm();
    if (length > 0.0) side -= side.dot(along) / (length * length) * along;
    const double side_norm = side.norm();
    const double bow = v.bow_sd * length * draw.Normal();
    s.bow_m = side_norm > 1e-12 ? Eigen::Vector3d(bow / side_norm * side) : Eigen::Vector3d::Zero();
    path.strokes.push_back(s);
    t += s.duration_s;
    from = s.to_m;
  }
  path.duration_s = t + pause(gesture.rest_after_s);

  // tremor: two sinusoids per axis with random frequency and phase; peak amplitude <= tremor_m
  if (v.tremor_m > 0.0) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int j = 0; j < 2; ++j) {
        TremorComponent c;
        c.axis = axis;
        c.amplitude_m = 0.5 * v.tremor_m * draw.Uniform(0.5, 1.0);
        c.frequency_Hz = draw.Uniform(v.tremor_min_Hz, v.tremor_max_Hz);
        c.phase_rad = draw.Uniform(0.0, 2.0 * std::numbers::pi);
        path.tremor.push_back(c);
      }
    }
  }
  return path;
}

Eigen::Vector3d GesturePath::PositionAt(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_s);
  // the movement: at rest until a stroke begins, then along it, then at its end
  Eigen::Vector3d p = start_m;
  for (const PlannedStroke& s : strokes) {
    if (t <= s.start_s) break;
    const double tau = std::min(1.0, (t - s.start_s) / s.duration_s);
    const double progress = MinJerk(tau);
    p = s.from_m + progress * (s.to_m - s.from_m) + 4.0 * progress * (1.0 - progress) * s.bow_m;
  }
  for (const TremorComponent& c : tremor)
    p(c.axis) += c.amplitude_m * std::sin(2.0 * std::numbers::pi * c.frequency_Hz * t + c.phase_rad);
  return ClampToWorkspace(p);
}

Eigen::Vector3d GesturePath::VelocityAt(double t_s) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (t_s < 0.0 || t_s > duration_s) return v;
  for (const PlannedStroke& s : strokes) {
    if (t_s <= s.start_s || t_s >= s.start_s + s.duration_s) continue;
    const double tau = (t_s - s.start_s) / s.duration_s;
    const double progress = MinJerk(tau);
    const double rate = MinJerkRate(tau) / s.duration_s;  // d progress / dt
    v = rate * ((s.to_m - s.from_m) + 4.0 * (1.0 - 2.0 * progress) * s.bow_m);
  }
  for (const TremorComponent& c : tremor) {
    const double w = 2.0 * std::numbers::pi * c.frequency_Hz;
    v(c.axis) += c.amplitude_m * w * std::cos(w * t_s + c.phase_rad);
  }
  // where the workspace clamp holds the position, it does not move
  const Eigen::Vector3d p = PositionAt(t_s);
  for (int a = 0; a < 3; ++a)
    if (std::abs(p(a)) >= kGestureWorkspaceHalfWidth_m) v(a) = 0.0;
  return v;
}

Performance GesturePath::Sample(double rate_Hz) const {
  HST_ASSERT(rate_Hz > 0.0 && "a sampling rate is positive");
  // k / rate with a small tolerance so a duration that is a whole number of periods keeps its end
  const long n = static_cast<long>(std::floor(duration_s * rate_Hz + 1e-9)) + 1;
  Performance out;
  out.t_s.resize(n);
  out.p_m.resize(n, 3);
  for (long k = 0; k < n; ++k) {
    out.t_s(k) = static_cast<double>(k) / rate_Hz;
    out.p_m.row(k) = PositionAt(out.t_s(k)).transpose();
  }
  return out;
}

Performance Perform(const Gesture& gesture, const HumanVariability& variability, std::uint64_t seed, double rate_Hz) {
  return PlanPerformance(gesture, variability, seed).Sample(rate_Hz);
}

std::uint64_t DemoSeed(std::uint64_t seed, int m) { return Mix(seed ^ Mix(static_cast<std::uint64_t>(m) + 1)); }

DemoSet PerformDemos(const Gesture& gesture, int count, std::uint64_t seed, const HumanVariability& variability,
                     double rate_Hz) {
  HST_ASSERT(count >= 0 && "a demo count is not negative");
  DemoSet set;
  set.input_name = "t";
  set.channels = {"x", "y", "z"};
  for (int m = 0; m < count; ++m) {
    Performance p = Perform(gesture, variability, DemoSeed(seed, m), rate_Hz);
    set.demos.push_back({std::move(p.t_s), std::move(p.p_m)});
  }
  return set;
}

}  // namespace hst::core
