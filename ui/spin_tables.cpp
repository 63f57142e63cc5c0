// The hand-spinning screen's result tables, each beside the thesis' numbers (seed 001, Tables
// 4.1, 5.1, 5.2) so a reader compares them row by row.
#include <imgui.h>

#include <cstdio>
#include <string>

#include "ui/spin_panel_parts.h"
#include "ui/test_hooks.h"

namespace hst::ui {

namespace {

constexpr ImGuiTableFlags kTable = ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp;
const ImVec4 kThesis(0.70f, 0.70f, 0.70f, 1.0f);

void Cell(const char* fmt, double v) {
  ImGui::TableNextColumn();
  ImGui::Text(fmt, v);
}

void ThesisCell(const char* fmt, double v) {
  ImGui::TableNextColumn();
  if (v > 0) ImGui::TextColored(kThesis, fmt, v);
  else ImGui::TextDisabled("–");
}

void Headers(std::initializer_list<const char*> names) {
  for (const char* n : names) ImGui::TableSetupColumn(n);
  ImGui::TableHeadersRow();
}

void Title(const char* text) {
  ImGui::Spacing();
  ImGui::TextColored(ImVec4(0.62f, 0.78f, 0.95f, 1.0f), "%s", text);
}

void ComponentTable(const core::SpinSession& s) {
  Title("Number of Gaussians (EM on t + 4 angles + 4 forces; the thesis chose K = 5 by BIC_λ)");
  if (s.K == 0) {
    ImGui::TextDisabled("Fit the learners to see the component count.");
    return;
  }
  if (!s.selection.empty() && ImGui::BeginTable("##spin.table.k", 5, kTable)) {
    Headers({"", "AIC", "BIC", "CAIC", "BIC_λ"});
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted("chosen K");
    for (int k : {s.chosen_k.aic, s.chosen_k.bic, s.chosen_k.caic, s.chosen_k.bic_lambda}) {
      ImGui::TableNextColumn();
      ImGui::Text("%d", k);
    }
    ImGui::EndTable();
    Expose("spin.table.k");
  }
  ImGui::Text("The learners used K = %d (%s).", s.K, s.k_reason.c_str());
}

void SpinTable(const core::SpinSession& s) {
  Title("Table 4.1: spin without catching, total angle (deg)");
  if (s.spin_table.empty()) {
    ImGui::TextDisabled("Run the study to fill this table.");
    return;
  }
  if (!ImGui::BeginTable("##spin.table.4_1", 7, kTable)) return;
  Headers({"profile", "median", "max", "min", "thesis median", "thesis max", "thesis min"});
  for (const core::SpinRow& r : s.spin_table) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(r.method.c_str());
    Cell("%.1f", r.median_deg);
    Cell("%.1f", r.max_deg);
    Cell("%.1f", r.min_deg);
    ThesisCell("%.0f", r.thesis_median_deg);
    ThesisCell("%.0f", r.thesis_max_deg);
    ThesisCell("%.0f", r.thesis_min_deg);
  }
  ImGui::EndTable();
  Expose("spin.table.4_1");
}

void TargetTable(const char* id, const char* title, const std::vector<core::TargetRow>& rows) {
  Title(title);
  if (rows.empty()) {
    ImGui::TextDisabled("Run the study to fill this table.");
    return;
  }
  if (!ImGui::BeginTable(id, 7, kTable)) return;
  Headers({"φ_d (deg)", "final (deg)", "time (s)", "mean |error| (deg)", "thesis final", "thesis time", "thesis error"});
  for (const core::TargetRow& r : rows) {
    ImGui::TableNextRow();
    Cell("%.0f", r.target_deg);
    Cell("%.2f", r.mean_final_deg);
    Cell("%.3f", r.mean_time_s);
    Cell("%.2f", r.mean_error_deg);
    ThesisCell("%.2f", r.thesis_final_deg);
    ThesisCell("%.3f", r.thesis_time_s);
    ThesisCell("%.2f", r.thesis_error_deg);
  }
  ImGui::EndTable();
  Expose(id + 2);
}

}  // namespace

void SpinResultTables(const SpinState& st) {
  if (!st.session) {
    ImGui::TextDisabled("No results yet: run the study (left), or fit and run single trials.");
    return;
  }
  const core::SpinSession& s = *st.session;
  ComponentTable(s);
  SpinTable(s);
  std::string catch_title = "Table 5.1: catching with the learned T_a";
  if (!s.catch_profile.empty()) catch_title += " (" + s.catch_profile + ")";
  TargetTable("##spin.table.5_1", catch_title.c_str(), s.catch_table);
  if (!s.ilc.empty()) {
    ImGui::Text("ILC: T_a = %.4f s after %zu iterations", s.learned_delay_s, s.ilc.size());
    ImGui::SameLine();
    ImGui::TextColored(kThesis, "(thesis: 0.129 s in 12 iterations)");
  }
  TargetTable("##spin.table.5_2", "Table 5.2: finger gaiting (regrasping, roll ≤ 25° per grasp)", s.gaiting_table);
}

}  // namespace hst::ui
