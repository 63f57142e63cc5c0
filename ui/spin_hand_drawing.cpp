// The hand and the disk seen from above, drawn with ImDrawList from the recorded joint angles,
// disk angle and tip forces (no physics here: the numbers come from the simulation's trace).
// The disk carries a pointer from its centre to the rim that starts at 12 o'clock and turns
// clockwise with the disk angle, so the angle reads like a clock hand; phi_d is a tick on the rim.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/spin_controller.h"
#include "ui/spin_panel_parts.h"
#include "ui/test_hooks.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr double kArrow_m_per_N = 0.005;  // 12 N squeeze -> a 6 cm arrow

// the world window shown: both fingers' reach around the disk
constexpr double kXMin = -0.32, kXMax = 0.32, kYMin = -0.20, kYMax = 0.16;

struct View {
  ImVec2 origin;  // screen position of world (0, 0)
  float scale;    // pixels per metre
  ImVec2 operator()(const Eigen::Vector2d& p) const {
    return {origin.x + static_cast<float>(p.x()) * scale, origin.y - static_cast<float>(p.y()) * scale};
  }
};

// the pose to draw: from the latest trial, else from the first demonstration
struct Pose {
  core::HandJoints q = core::HandJoints::Zero();
  core::TipForces f = core::TipForces::Zero();
  double disk_rad = 0.0;
  bool disk_known = false;
  std::string phase;
};

bool PoseAt(const SpinState& s, double t_s, Pose* pose) {
  if (s.trial && s.trial->trace.samples() > 0) {
    const core::TrialTrace& tr = s.trial->trace;
    const double dt = tr.samples() > 1 ? tr.t_s(1) - tr.t_s(0) : 1.0;
    const int i = std::clamp(static_cast<int>(std::lround((t_s - tr.t_s(0)) / dt)), 0, tr.samples() - 1);
    pose->q = tr.q_rad.row(i).transpose();
    pose->f = tr.f_N.row(i).transpose();
    pose->disk_rad = tr.disk_angle_rad(i);
    pose->disk_known = true;
    if (i < static_cast<int>(tr.phase.size())) pose->phase = core::HandPhaseName(tr.phase[i]);
    return true;
  }
  if (s.session && !s.session->demos.demos.empty()) {
    const core::Demonstration& d = s.session->demos.demos[0];
    const double dt = d.samples() > 1 ? d.input(1) - d.input(0) : 1.0;
    const int i = std::clamp(static_cast<int>(std::lround((t_s - d.input(0)) / dt)), 0, d.samples() - 1);
    pose->q = d.values.row(i).head<4>().transpose();
    pose->f = d.values.row(i).tail<4>().transpose();
    pose->phase = "demonstration 1";
    return true;
  }
  return false;
}

void Arrow(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 color, float thickness) {
  dl->AddLine(a, b, color, thickness);
  const float dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
  if (len < 4.0f) return;
  const float ux = dx / len, uy = dy / len, head = std::min(8.0f, 0.4f * len);
  dl->AddTriangleFilled(b, ImVec2(b.x - head * ux + 0.5f * head * uy, b.y - head * uy - 0.5f * head * ux),
                        ImVec2(b.x - head * ux - 0.5f * head * uy, b.y - head * uy + 0.5f * head * ux), color);
}

}  // namespace

void SpinHandDrawing(const SpinState& s, double time_s, ImVec2 size) {
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImGui::Dummy(size);
  Expose("spin.hand");
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  dl->AddRectFilled(p0, p1, IM_COL32(24, 26, 32, 255), 4.0f);
  dl->PushClipRect(p0, p1, true);

  const core::HandGeometry& hand = s.hand;
  const float scale = std::min(size.x / static_cast<float>(kXMax - kXMin), size.y / static_cast<float>(kYMax - kYMin));
  const float cx = p0.x + 0.5f * size.x - static_cast<float>(0.5 * (kXMin + kXMax)) * scale;
  const float cy = p0.y + 0.5f * size.y + static_cast<float>(0.5 * (kYMin + kYMax)) * scale;
  const View view{{cx, cy}, scale};
  const ImVec2 center = view(hand.disk_center_W_m);
  const float R = static_cast<float>(hand.disk_radius_m) * scale;

  Pose pose;
  const bool have_pose = PoseAt(s, time_s, &pose);

  // the disk on its bearing
  dl->AddCircleFilled(center, R, IM_COL32(70, 78, 92, 255), 64);
  dl->AddCircle(center, R, IM_COL32(150, 160, 175, 255), 64, 1.5f);
  dl->AddCircleFilled(center, 3.0f, IM_COL32(150, 160, 175, 255));
  ExposeRect("spin.hand.disk", ImVec2(center.x - R, center.y - R), ImVec2(center.x + R, center.y + R));
  const double target = s.trial ? s.trial->outcome.target_deg : 0.0;
  if (target > 0) {
    const double a = target / kDeg;
    const ImVec2 in(center.x + 0.86f * R * static_cast<float>(std::sin(a)), center.y - 0.86f * R * static_cast<float>(std::cos(a)));
    const ImVec2 out(center.x + 1.12f * R * static_cast<float>(std::sin(a)), center.y - 1.12f * R * static_cast<float>(std::cos(a)));
    dl->AddLine(in, out, plot::palette::kYellow, 3.0f);
    dl->AddText(ImVec2(out.x + 4, out.y - ImGui::GetFontSize() * 0.5f), plot::palette::kYellow, "φ_d");
  }
  if (pose.disk_known) {
    // clockwise from 12 o'clock, like the thesis' angle
    const double a = pose.disk_rad;
    const ImVec2 tip(center.x + 0.92f * R * static_cast<float>(std::sin(a)), center.y - 0.92f * R * static_cast<float>(std::cos(a)));
    dl->AddLine(center, tip, plot::palette::kBluishGreen, 4.0f);
    dl->AddCircleFilled(tip, 5.0f, plot::palette::kBluishGreen);
  }

  if (have_pose) {
    const ImU32 tip_colors[2] = {plot::palette::kSkyBlue, plot::palette::kOrange};
    for (int f = 0; f < 2; ++f) {
      const core::PlanarFinger& finger = hand.fingers[f];
      const Eigen::Vector2d q = core::FingerJoints(pose.q, f);
      const Eigen::Vector2d elbow = finger.base_W_m + finger.l1_m * Eigen::Vector2d(std::cos(q(0)), std::sin(q(0)));
      const Eigen::Vector2d tip = core::TipPosition(hand, pose.q, f);
      dl->AddLine(view(finger.base_W_m), view(elbow), IM_COL32(200, 200, 205, 255), 0.016f * scale);
      dl->AddLine(view(elbow), view(tip), IM_COL32(200, 200, 205, 255), 0.016f * scale);
      dl->AddCircleFilled(view(finger.base_W_m), 0.012f * scale, IM_COL32(120, 120, 128, 255));
      dl->AddCircleFilled(view(elbow), 0.009f * scale, IM_COL32(120, 120, 128, 255));
      dl->AddCircleFilled(view(tip), static_cast<float>(hand.tip_radius_m) * scale, tip_colors[f], 24);
      // the force the tip applies on the disk
      const double fn = pose.f(2 * f), ft = pose.f(2 * f + 1);
      if (std::hypot(fn, ft) > 0.3) {
        const Eigen::Vector2d force = core::ContactToWorld(core::ContactFrameAt(hand, tip), fn, ft);
        Arrow(dl, view(tip), view(tip + kArrow_m_per_N * force), IM_COL32(245, 245, 245, 255), 2.0f);
      }
    }
  }

  // what the picture shows, top left
  const ImVec2 text(p0.x + 8, p0.y + 6);
  char buf[64];
  std::snprintf(buf, sizeof buf, "t = %.2f s", time_s);
  std::string line = have_pose ? buf : "no trial yet";
  if (pose.disk_known) {
    std::snprintf(buf, sizeof buf, "   disk %.1f°", pose.disk_rad * kDeg);
    line += buf;
  }
  if (!pose.phase.empty()) line += "   " + pose.phase;
  dl->AddText(text, IM_COL32(220, 220, 220, 255), line.c_str());
  dl->PopClipRect();
}

}  // namespace hst::ui
