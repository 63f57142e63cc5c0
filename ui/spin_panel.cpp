#include "ui/spin_panel.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ui/imgui_setup.h"
#include "ui/spin_panel_parts.h"
#include "ui/test_hooks.h"

namespace hst::ui {

namespace {

constexpr core::SelectionMethod kCriteria[] = {core::SelectionMethod::kBicLambda, core::SelectionMethod::kBic,
                                               core::SelectionMethod::kAic, core::SelectionMethod::kCaic};
constexpr const char* kCriterionTitles[] = {"BIC_λ (thesis)", "BIC", "AIC", "CAIC"};

std::string Fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// a full-width button that becomes an intent to run `job`
void JobButton(const char* label, const char* name, SpinJob job, SpinIntents* out) {
  if (ImGui::Button(label, ImVec2(-1, 0))) out->run = job;
  Expose(name);
}

void Heading(const char* text) {
  ImGui::Spacing();
  ImGui::TextColored(ImVec4(0.62f, 0.78f, 0.95f, 1.0f), "%s", text);
  ImGui::Separator();
}

// one line about the latest trial, in the thesis' terms
std::string TrialSummary(const SpinTrial& t) {
  std::string s = t.title + ": ";
  if (t.outcome.target_deg > 0)
    s += "final " + Fixed(t.outcome.final_deg, 1) + "°, error " + (t.outcome.error_deg >= 0 ? "+" : "") +
         Fixed(t.outcome.error_deg, 1) + "°, " + Fixed(t.outcome.completion_s, 2) + " s";
  else
    s += "disk turned " + Fixed(t.outcome.final_deg, 1) + "°, released at " +
         Fixed(t.outcome.release_speed_deg_per_s, 0) + " °/s";
  return s;
}

SpinIntents Controls(const SpinState& st) {
  SpinIntents out;
  const SpinSettings& g = st.settings;
  const bool busy = st.running.has_value();
  ImGui::PushItemWidth(-ImGui::GetFontSize() * 6.5f);
  ImGui::BeginDisabled(busy || !st.service_available);

  Heading("Demonstrations");
  int demos = g.demos;
  if (ImGui::SliderInt("demos M", &demos, 1, 12)) out.demos = demos;
  Expose("spin.demos");
  JobButton("Record demonstrations", "spin.record", SpinJob::kRecordDemos, &out);

  Heading("Learning");
  for (int i = 0; i < kSpinMethodCount; ++i) {
    if (ImGui::RadioButton(kSpinMethods[i], g.method == i)) out.method = i;
    Expose("spin.method." + std::to_string(i));
    if (i + 1 < kSpinMethodCount) ImGui::SameLine();
  }
  int k = g.K;
  if (ImGui::InputInt("K (0 = auto)", &k)) out.K = std::clamp(k, 0, 30);
  Expose("spin.k");
  int c = 0;
  for (int i = 0; i < 4; ++i)
    if (kCriteria[i] == g.criterion) c = i;
  ImGui::BeginDisabled(g.K > 0);
  if (ImGui::Combo("criterion", &c, kCriterionTitles, 4)) out.criterion = kCriteria[c];
  Expose("spin.criterion");
  ImGui::EndDisabled();
  JobButton("Fit the three learners", "spin.fit", SpinJob::kFit, &out);

  Heading("Reproduction (PD + J^T F_d)");
  JobButton("Spin without catching", "spin.run", SpinJob::kRun, &out);
  float target = static_cast<float>(g.target_deg);
  if (ImGui::SliderFloat("φ_d (deg)", &target, 30.0f, 300.0f, "%.0f")) out.target_deg = std::round(target);
  Expose("spin.target");
  JobButton("Learn T_a by ILC", "spin.ilc", SpinJob::kIlc, &out);
  JobButton("Spin and catch at φ_d", "spin.catch", SpinJob::kCatch, &out);
  JobButton("Finger gaiting to φ_d", "spin.gaiting", SpinJob::kGaiting, &out);

  Heading("Study (thesis Tables 4.1, 5.1, 5.2)");
  int trials = g.trials;
  if (ImGui::SliderInt("trials", &trials, 1, 20)) out.trials = trials;
  Expose("spin.trials");
  JobButton("Run the whole study", "spin.study", SpinJob::kStudy, &out);
  ImGui::EndDisabled();
  ImGui::PopItemWidth();

  ImGui::Spacing();
  if (!st.service_available) {
    ImGui::TextDisabled("The simulation is not attached to this app.");
  } else if (busy) {
    const float fraction = st.total > 0 ? static_cast<float>(st.done) / st.total : 0.0f;
    const std::string label = st.stage + (st.total > 0 ? " " + std::to_string(st.done) + "/" + std::to_string(st.total) : "");
    ImGui::ProgressBar(fraction, ImVec2(-1, 0), label.c_str());
    Expose("spin.progress");
  } else if (!st.error.empty()) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(0.95f, 0.45f, 0.35f, 1.0f), "%s", st.error.c_str());
    ImGui::PopTextWrapPos();
    Expose("spin.error");
  } else if (st.trial) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(TrialSummary(*st.trial).c_str());
    ImGui::PopTextWrapPos();
    Expose("spin.summary");
  } else if (st.session && !st.session->profiles.empty()) {
    ImGui::TextDisabled("Profiles learned with K = %d. Spin, catch, or run the study.", st.session->K);
  } else if (st.session && !st.session->demos.demos.empty()) {
    ImGui::TextDisabled("%d demonstrations recorded. Fit the learners next.", st.session->demos.demo_count());
  } else {
    ImGui::TextDisabled("Start with Record demonstrations or Fit.");
  }
  return out;
}

// the drawing's time slider and play toggle
void HandView(const SpinState& st, SpinView* view, double dt_s, ImVec2 size) {
  const core::TrialTrace* trace = st.trial ? &st.trial->trace : nullptr;
  const double end_s = trace && trace->samples() > 0 ? trace->t_s(trace->samples() - 1) : 0.0;
  if (view->results_seen != st.results) {
    view->results_seen = st.results;
    view->time_s = -1.0;
    view->playing = false;
  }
  if (view->playing && trace) {
    view->time_s = (view->time_s < 0 ? 0.0 : view->time_s) + dt_s;
    if (view->time_s >= end_s) {
      view->time_s = end_s;
      view->playing = false;
    }
  }
  const double shown = view->time_s < 0 ? end_s : view->time_s;
  const float row = ImGui::GetFrameHeightWithSpacing();
  SpinHandDrawing(st, shown, ImVec2(size.x, std::max(10.0f, size.y - row)));
  ImGui::BeginDisabled(!trace);
  if (ImGui::Button(view->playing ? "Pause" : "Play")) {
    if (!view->playing && shown >= end_s) view->time_s = 0.0;
    view->playing = !view->playing;
  }
  Expose("spin.play");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1);
  float t = static_cast<float>(shown);
  if (ImGui::SliderFloat("##time", &t, 0.0f, static_cast<float>(std::max(end_s, 0.001)), "t = %.2f s")) {
    view->time_s = t;
    view->playing = false;
  }
  Expose("spin.time");
  ImGui::EndDisabled();
}

void TrialTab(const SpinState& st, ImVec2 size) {
  const float gap = ImGui::GetStyle().ItemSpacing.y;
  const float top = std::floor((size.y - gap) * 0.58f);
  SpinTrialPlot(st, ImVec2(size.x, top));
  SpinIlcPlots(st, ImVec2(size.x, size.y - top - gap));
}

}  // namespace

Intents DrawSpinPanel(const Snapshot& s, SpinView* view) {
  Intents intents;
  const SpinState& st = s.app.spin;
  ImGui::PushFont(HeadingFont());
  ImGui::TextUnformatted("Hand spinning");
  ImGui::PopFont();
  ImGui::SameLine();
  ImGui::TextDisabled("  a two-finger hand spins a disk (MuJoCo), learned from kinesthetic demonstrations");

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const float left_w = std::floor(std::clamp(avail.x * 0.35f, ImGui::GetFontSize() * 18.0f, ImGui::GetFontSize() * 26.0f));

  ImGui::BeginChild("##spin_left", ImVec2(left_w, avail.y), false);
  intents.spin = Controls(st);
  ImGui::Spacing();
  const ImVec2 rest = ImGui::GetContentRegionAvail();
  HandView(st, view, s.dt_s, ImVec2(rest.x, std::max(rest.y, ImGui::GetFontSize() * 10.0f)));
  ImGui::EndChild();
  ImGui::SameLine(0, gap);

  ImGui::BeginChild("##spin_right", ImVec2(avail.x - left_w - gap, avail.y), false);
  // the state drives the tabs until ImGui shows the state's tab (again after a job changed it);
  // otherwise a click on a tab becomes an intent
  const bool request = view->synced_tab != st.tab;
  std::optional<SpinTab> shown;
  if (ImGui::BeginTabBar("##spin_tabs")) {
    const struct {
      SpinTab tab;
      const char* title;
      const char* name;
    } tabs[] = {{SpinTab::kProfiles, "Profiles", "spin.tab.profiles"},
                {SpinTab::kTrial, "Trial and ILC", "spin.tab.trial"},
                {SpinTab::kResults, "Results vs thesis", "spin.tab.results"}};
    for (const auto& t : tabs) {
      const bool open =
          ImGui::BeginTabItem(t.title, nullptr, request && st.tab == t.tab ? ImGuiTabItemFlags_SetSelected : 0);
      Expose(t.name);
      if (!open) continue;
      shown = t.tab;
      const ImVec2 size = ImGui::GetContentRegionAvail();
      switch (t.tab) {
        case SpinTab::kProfiles: SpinProfilePlots(st, size); break;
        case SpinTab::kTrial: TrialTab(st, size); break;
        case SpinTab::kResults:
          ImGui::BeginChild("##spin_results", size, false);
          SpinResultTables(st);
          ImGui::EndChild();
          break;
      }
      ImGui::EndTabItem();
    }
    ImGui::EndTabBar();
  }
  if (shown && *shown == st.tab) view->synced_tab = st.tab;
  else if (shown && !request) intents.spin.tab = *shown;
  ImGui::EndChild();
  return intents;
}

void StartSpinJob(SpinJob job, SpinService* service, AppState* state) {
  SpinState& st = state->spin;
  if (!service) {
    state->status = {"The hand-spinning simulation is not available here", Severity::kWarning, state->time_s};
    return;
  }
  if (st.running) return;  // one job at a time; the buttons are disabled meanwhile
  service->Submit(job, st.settings);
  st.running = job;
  st.stage = "starting";
  st.done = st.total = 0;
  st.error.clear();
  // the tab that shows what the job produces
  switch (job) {
    case SpinJob::kRecordDemos:
    case SpinJob::kFit: st.tab = SpinTab::kProfiles; break;
    case SpinJob::kStudy: st.tab = SpinTab::kResults; break;
    default: st.tab = SpinTab::kTrial; break;
  }
}

}  // namespace hst::ui
