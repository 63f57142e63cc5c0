// The hand-spinning screen's plots: the learned profiles against the demonstrations, the latest
// trial's disk angle, and the ILC of the catch delay.
#include <imgui.h>

#include <cmath>
#include <string>
#include <vector>

#include "ui/spin_panel_parts.h"
#include "ui/widget_plot.h"

namespace hst::ui {

namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr int kDemoStride = 4;
constexpr double kThesisDelay_s = 0.129;  // thesis: T_a after 12 ILC iterations
constexpr const char* kAngleNames[] = {"q11", "q12", "q21", "q22"};
constexpr const char* kForceNames[] = {"fn1", "ft1", "fn2", "ft2"};

std::vector<double> Column(const Eigen::MatrixXd& m, int c, double scale) {
  std::vector<double> v(static_cast<size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) v[i] = m(i, c) * scale;
  return v;
}

std::vector<double> Vec(const Eigen::VectorXd& m, double scale = 1.0) {
  std::vector<double> v(static_cast<size_t>(m.size()));
  for (Eigen::Index i = 0; i < m.size(); ++i) v[i] = m(i) * scale;
  return v;
}

// one of the two profile plots: channels [first, first + 4) of the demos (offset in the demo
// columns), the profile's mean and sd, scaled for display
void ProfilePlot(const char* id, const std::string& title, const char* y_label, const char* const* names,
                 const core::DemoSet* demos, int demo_offset, const core::LearnedProfile* profile,
                 const Eigen::MatrixXd* mean, const Eigen::MatrixXd* sd, double scale, ImVec2 size) {
  if (!plot::Begin(id, size, {.title = title.c_str(), .x = {.label = "time (s)", .pad = 0.0},
                              .y = {.label = y_label}, .automation_name = id + 2}))
    return;
  for (int c = 0; c < 4; ++c) {
    const ImU32 color = plot::AutoColor(c);
    if (demos)
      for (const core::Demonstration& d : demos->demos) {
        // every 4th sample: the noisy force channels of four demos would overrun a plot's vertex budget
        std::vector<double> t, v;
        for (int i = 0; i < d.samples(); i += kDemoStride) {
          t.push_back(d.input(i));
          v.push_back(d.values(i, demo_offset + c) * scale);
        }
        plot::Line((std::string("##demo ") + names[c]).c_str(), t.data(), v.data(), static_cast<int>(t.size()),
                   {.color = plot::WithAlpha(color, profile ? 0.3f : 0.8f), .thickness = 1.0f});
      }
    if (!profile) continue;
    const core::ReferenceProfile& r = profile->reference;
    const int n = r.samples();
    std::vector<double> t(n), m = Column(*mean, c, scale), lo(n), hi(n);
    for (int i = 0; i < n; ++i) {
      t[i] = r.t0_s + r.dt_s * i;
      const double s2 = sd->rows() == n ? 2.0 * (*sd)(i, c) * scale : 0.0;
      lo[i] = m[i] - s2;
      hi[i] = m[i] + s2;
    }
    plot::Band(names[c], t.data(), lo.data(), hi.data(), n, {.color = color, .alpha = 0.22f});
    plot::Line(names[c], t.data(), m.data(), n, {.color = color, .thickness = 2.0f});
  }
  plot::End();
}

}  // namespace

const core::LearnedProfile* ChosenProfile(const SpinState& s) {
  if (!s.session) return nullptr;
  for (const core::LearnedProfile& p : s.session->profiles)
    if (p.method == kSpinMethods[s.settings.method]) return &p;
  return nullptr;
}

void SpinProfilePlots(const SpinState& s, ImVec2 size) {
  const core::DemoSet* demos = s.session && !s.session->demos.demos.empty() ? &s.session->demos : nullptr;
  const core::LearnedProfile* p = ChosenProfile(s);
  std::string what = p ? p->method + " (K = " + std::to_string(p->K) + "), GMR mean ±2σ over the demonstrations"
                   : demos ? std::string("the demonstrations (fit to see a learned profile)")
                           : std::string("record demonstrations to begin");
  const float gap = ImGui::GetStyle().ItemSpacing.y;
  const float h = std::floor((size.y - gap) / 2);
  ProfilePlot("##spin.angles", "Joint angles: " + what, "angle (deg)", kAngleNames, demos, 0, p,
              p ? &p->reference.q_rad : nullptr, p ? &p->q_sd_rad : nullptr, kDeg, ImVec2(size.x, h));
  ProfilePlot("##spin.forces", "Tip forces F_d (normal, tangential)", "force (N)", kForceNames, demos, 4, p,
              p ? &p->reference.f_N : nullptr, p ? &p->f_sd_N : nullptr, 1.0, ImVec2(size.x, size.y - h - gap));
}

void SpinTrialPlot(const SpinState& s, ImVec2 size) {
  const SpinTrial* trial = s.trial.get();
  const std::string title = trial ? "Disk angle: " + trial->title : std::string("Disk angle (run a trial)");
  if (!plot::Begin("##spin.trial_plot", size, {.title = title.c_str(), .x = {.label = "time (s)", .pad = 0.0},
                                               .y = {.label = "disk angle (deg, clockwise)"},
                                               .automation_name = "spin.trial_plot"}))
    return;
  if (trial && trial->trace.samples() > 0) {
    const core::TrialTrace& tr = trial->trace;
    const std::vector<double> t = Vec(tr.t_s), a = Vec(tr.disk_angle_rad, kDeg);
    plot::Line("disk angle", t.data(), a.data(), tr.samples(), {.role = plot::Role::kModel, .thickness = 2.0f});
    std::vector<double> ft, fa;
    for (const core::VisionFrame& f : tr.frames)
      if (f.detected && f.capture_time_s <= tr.t_s(tr.samples() - 1)) {
        ft.push_back(f.capture_time_s);
        fa.push_back(f.angle_rad * kDeg);
      }
    if (!ft.empty())
      plot::Markers("camera frames", ft.data(), fa.data(), static_cast<int>(ft.size()),
                    {.color = plot::palette::kSkyBlue, .shape = plot::Marker::kSquare, .size = 2.5f});
    if (trial->outcome.target_deg > 0)
      plot::HLine("φ_d", trial->outcome.target_deg, {.role = plot::Role::kReference, .thickness = 1.0f, .dashed = true});
    if (std::isfinite(trial->outcome.fire_time_s) && trial->outcome.fire_time_s > 0)
      plot::VLine("catch fired", trial->outcome.fire_time_s, {.color = plot::palette::kVermillion, .thickness = 1.0f,
                                                              .dashed = true});
  }
  plot::End();
}

void SpinIlcPlots(const SpinState& s, ImVec2 size) {
  const std::vector<core::IlcIteration>* ilc = s.session && !s.session->ilc.empty() ? &s.session->ilc : nullptr;
  std::vector<double> k, delay, error;
  if (ilc)
    for (const core::IlcIteration& it : *ilc) {
      k.push_back(it.iteration);
      delay.push_back(it.delay_s);
      error.push_back(it.error_deg);
    }
  const int n = static_cast<int>(k.size());
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float w = std::floor((size.x - gap) / 2);
  const std::string title = ilc ? "Catch delay T_a (ILC, " + s.session->catch_profile + ")" : std::string("Catch delay T_a (learn it by ILC)");
  if (plot::Begin("##spin.ilc_delay", ImVec2(w, size.y), {.title = title.c_str(),
                                                          .x = {.label = "iteration", .integer = true},
                                                          .y = {.label = "T_a (s)"},
                                                          .automation_name = "spin.ilc_delay"})) {
    plot::HLine("thesis 0.129 s", kThesisDelay_s, {.role = plot::Role::kReference, .thickness = 1.0f, .dashed = true});
    if (n > 0) {
      plot::Line("T_a", k.data(), delay.data(), n, {.role = plot::Role::kModel});
      plot::Markers("T_a", k.data(), delay.data(), n, {.role = plot::Role::kModel});
    }
    plot::End();
  }
  ImGui::SameLine(0, gap);
  if (plot::Begin("##spin.ilc_error", ImVec2(size.x - w - gap, size.y),
                  {.title = "Final-angle error per iteration", .x = {.label = "iteration", .integer = true},
                   .y = {.label = "φ_final − φ_d (deg)"}, .automation_name = "spin.ilc_error"})) {
    plot::HLine("##zero", 0.0, {.color = IM_COL32(255, 255, 255, 90), .thickness = 1.0f});
    if (n > 0) {
      plot::Line("error", k.data(), error.data(), n, {.role = plot::Role::kTrainee});
      plot::Markers("error", k.data(), error.data(), n, {.role = plot::Role::kTrainee});
    }
    plot::End();
  }
}

}  // namespace hst::ui
