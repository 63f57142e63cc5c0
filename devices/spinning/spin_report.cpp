#include "devices/spinning/spin_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv_io.h"
#include "core/error.h"
#include "core/spin_profiles.h"
#include "devices/spinning/spin_files.h"
#include "devices/spinning/spin_plot.h"

namespace hst::spin {
namespace {

using Json = nlohmann::json;
constexpr double kRadToDeg = 180.0 / M_PI;

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// shortest text that reads back to the same double
std::string Exact(double v) {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  for (int p = 6; p <= 17; ++p) {
    std::snprintf(buf, sizeof(buf), "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

Json Finite(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json TargetRowJson(const core::TargetRow& row) {
  Json trials = Json::array();
  for (const core::TrialOutcome& t : row.trials)
    trials.push_back({{"final_deg", t.final_deg}, {"time_s", t.completion_s}, {"error_deg", t.error_deg},
                      {"fire_time_s", Finite(t.fire_time_s)}, {"finished", t.finished}});
  return {{"target_deg", row.target_deg},
          {"mean_final_deg", row.mean_final_deg},
          {"mean_time_s", row.mean_time_s},
          {"mean_error_deg", row.mean_error_deg},
          {"rms_error_deg", row.rms_error_deg},
          {"trials", trials},
          {"thesis", {{"final_deg", row.thesis_final_deg}, {"time_s", row.thesis_time_s}, {"error_deg", row.thesis_error_deg}}}};
}

std::vector<double> Col(const Eigen::MatrixXd& m, int c, double scale = 1.0) {
  std::vector<double> v(m.rows());
  for (Eigen::Index i = 0; i < m.rows(); ++i) v[i] = m(i, c) * scale;
  return v;
}
std::vector<double> Vec(const Eigen::VectorXd& x, double scale = 1.0) {
  std::vector<double> v(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) v[i] = x(i) * scale;
  return v;
}

const core::TrialTrace* FindTrace(const core::SpinSession& s, const std::string& name) {
  for (const auto& [n, t] : s.example_traces)
    if (n == name) return &t;
  return nullptr;
}

}  // namespace

std::string SessionJson(const core::SpinSession& s, const CameraCheck& camera, double seconds) {
  Json j;
  j["seed"] = s.seed;
  j["vision"] = s.vision_backend;
  j["seconds"] = seconds;
  j["bearing_friction_Nm"] = s.params.bearing_friction_Nm;
  Json demos = Json::array();
  for (size_t m = 0; m < s.demo_outcomes.size(); ++m)
    demos.push_back({{"samples", s.demos.demos[m].samples()},
                     {"release_speed_deg_per_s", s.demo_outcomes[m].release_speed_deg_per_s},
                     {"angle_at_end_deg", s.demo_outcomes[m].final_deg}});
  j["demos"] = {{"M", s.demos.demo_count()}, {"channels", s.demos.channels}, {"each", demos}};
  Json selection = Json::array();
  for (const core::CriterionRow& r : s.selection)
    selection.push_back({{"K", r.K}, {"loglik", r.loglik}, {"aic", r.aic}, {"bic", r.bic}, {"caic", r.caic}, {"bic_lambda", r.bic_lambda}});
  j["selection"] = selection;
  j["chosen_K"] = {{"aic", s.chosen_k.aic}, {"bic", s.chosen_k.bic}, {"caic", s.chosen_k.caic},
                   {"bic_lambda", s.chosen_k.bic_lambda}, {"used", s.K}, {"reason", s.k_reason}};
  Json profiles = Json::array();
  for (const core::LearnedProfile& p : s.profiles)
    profiles.push_back({{"method", p.method}, {"K", p.K}, {"k_criterion", p.k_criterion},
                        {"iterations", p.iterations}, {"fit_seconds", p.fit_seconds}});
  j["profiles"] = profiles;
  Json t41 = Json::array();
  for (const core::SpinRow& r : s.spin_table)
    t41.push_back({{"method", r.method}, {"median_deg", r.median_deg}, {"max_deg", r.max_deg}, {"min_deg", r.min_deg},
                   {"trials_deg", r.total_deg},
                   {"thesis", {{"median_deg", r.thesis_median_deg}, {"max_deg", r.thesis_max_deg}, {"min_deg", r.thesis_min_deg}}}});
  j["table_4_1"] = t41;
  Json ilc = Json::array();
  for (const core::IlcIteration& it : s.ilc)
    ilc.push_back({{"iteration", it.iteration}, {"delay_s", it.delay_s}, {"final_deg", it.final_deg}, {"error_deg", it.error_deg}});
  j["ilc"] = {{"target_deg", s.params.ilc.target_deg}, {"gain_s_per_deg", s.params.ilc.gain_s_per_deg},
              {"iterations", ilc}, {"learned_delay_s", s.learned_delay_s}, {"thesis_delay_s", 0.129}, {"thesis_iterations", 12}};
  j["catch_profile"] = s.catch_profile;
  Json t51 = Json::array(), t52 = Json::array();
  for (const core::TargetRow& r : s.catch_table) t51.push_back(TargetRowJson(r));
  for (const core::TargetRow& r : s.gaiting_table) t52.push_back(TargetRowJson(r));
  j["table_5_1"] = t51;
  j["table_5_2"] = t52;
  if (camera.available)
    j["camera"] = {{"frames", camera.frames}, {"missed", camera.missed}, {"rms_error_deg", camera.rms_error_deg},
                   {"max_error_deg", camera.max_error_deg}, {"ms_per_frame", camera.ms_per_frame},
                   {"target_deg", camera.target_deg}, {"final_deg", camera.final_deg}};
  return j.dump();
}

std::string TraceCsv(const core::TrialTrace& tr, int every) {
  std::ostringstream out;
  out << "t,phase,disk_deg,disk_speed_deg_per_s";
  for (const char* n : {"q11", "q12", "q21", "q22"}) out << ',' << n;
  for (const char* n : {"q11_ref", "q12_ref", "q21_ref", "q22_ref"}) out << ',' << n;
  for (const char* n : {"fn1", "ft1", "fn2", "ft2"}) out << ',' << n;
  for (const char* n : {"fn1_ref", "ft1_ref", "fn2_ref", "ft2_ref"}) out << ',' << n;
  for (const char* n : {"tau11", "tau12", "tau21", "tau22"}) out << ',' << n;
  out << '\n';
  for (int i = 0; i < tr.samples(); i += std::max(1, every)) {
    out << Exact(tr.t_s(i)) << ',' << core::HandPhaseName(tr.phase[i]) << ',' << Exact(tr.disk_angle_rad(i) * kRadToDeg)
        << ',' << Exact(tr.disk_speed_rad_per_s(i) * kRadToDeg);
    for (const Eigen::MatrixXd* m : {&tr.q_rad, &tr.q_ref_rad, &tr.f_N, &tr.f_ref_N, &tr.tau_Nm})
      for (int c = 0; c < 4; ++c) out << ',' << Exact((*m)(i, c));
    out << '\n';
  }
  return out.str();
}

Image DemoFigure(const core::SpinSession& s) {
  // thesis Figs. 3.9, 4.4, 4.5: demonstrations (grey) and the learned profiles
  const char* titles[4] = {"finger 1 joint angles", "finger 2 joint angles", "finger 1 tip forces", "finger 2 tip forces"};
  const char* ylabels[4] = {"angle (deg)", "angle (deg)", "force (N)", "force (N)"};
  std::vector<PlotPanel> panels(4);
  for (int p = 0; p < 4; ++p) {
    panels[p].title = titles[p];
    panels[p].x_label = "t (s)";
    panels[p].y_label = ylabels[p];
  }
  for (int p = 0; p < 4; ++p) {
    const int c0 = (p % 2) * 2 + (p >= 2 ? 4 : 0);  // first channel of the panel
    const double scale = p < 2 ? kRadToDeg : 1.0;
    for (size_t m = 0; m < s.demos.demos.size(); ++m)
      for (int c = c0; c < c0 + 2; ++c) {
        PlotSeries d;
        d.name = (m == 0 && c == c0) ? "demonstrations" : "";
        d.x = Vec(s.demos.demos[m].input);
        d.y = Col(s.demos.demos[m].values, c, scale);
        d.rgb = {170, 170, 170};
        d.thickness = 1;
        panels[p].series.push_back(std::move(d));
      }
    for (size_t k = 0; k < s.profiles.size(); ++k) {
      const core::ReferenceProfile& r = s.profiles[k].reference;
      for (int c = c0; c < c0 + 2; ++c) {
        PlotSeries g;
        g.name = c == c0 ? s.profiles[k].method : "";
        for (int i = 0; i < r.samples(); ++i) g.x.push_back(r.t0_s + r.dt_s * i);
        g.y = Col(c < 4 ? r.q_rad : r.f_N, c % 4, scale);
        g.rgb = PlotColour(static_cast<int>(k));
        panels[p].series.push_back(std::move(g));
      }
    }
  }
  return DrawPlots(panels, 2);
}

Image SpinFigure(const core::SpinSession& s) {
  PlotPanel angle{"disk angle, spinning without catching", "t (s)", "angle (deg)", {}, {}};
  PlotPanel speed{"disk speed", "t (s)", "speed (deg/s)", {}, {}};
  int k = 0;
  for (const auto& [name, tr] : s.example_traces) {
    if (name.rfind("spin ", 0) != 0) continue;
    PlotSeries a;
    a.name = name.substr(5);
    a.x = Vec(tr.t_s);
    a.y = Vec(tr.disk_angle_rad, kRadToDeg);
    a.rgb = PlotColour(k);
    PlotSeries w = a;
    w.y = Vec(tr.disk_speed_rad_per_s, kRadToDeg);
    angle.series.push_back(std::move(a));
    speed.series.push_back(std::move(w));
    ++k;
  }
  return DrawPlots({angle, speed}, 2);
}

Image CatchFigure(const core::SpinSession& s) {
  PlotPanel spin{"catching with the learned T_a (Table 5.1)", "t (s)", "disk angle (deg)", {}, {}};
  PlotPanel gait{"finger gaiting (Table 5.2)", "t (s)", "disk angle (deg)", {}, {}};
  int k = 0;
  for (const core::TargetRow& row : s.catch_table) {
    spin.h_lines.push_back(row.target_deg);
    gait.h_lines.push_back(row.target_deg);
    const std::string t = std::to_string(static_cast<int>(row.target_deg));
    for (auto [prefix, panel] : {std::pair{"catch ", &spin}, std::pair{"gaiting ", &gait}}) {
      if (const core::TrialTrace* tr = FindTrace(s, prefix + t)) {
        PlotSeries a;
        a.name = "phi_d = " + t;
        a.x = Vec(tr->t_s);
        a.y = Vec(tr->disk_angle_rad, kRadToDeg);
        a.rgb = PlotColour(k);
        panel->series.push_back(std::move(a));
      }
    }
    ++k;
  }
  return DrawPlots({spin, gait}, 2);
}

Image IlcFigure(const core::SpinSession& s) {
  // thesis Fig. 5.2
  PlotPanel delay{"ILC of the catch delay (eq. 5.3)", "iteration", "T_a (s)", {}, {0.129}};
  PlotPanel error{"final angle error", "iteration", "phi_final - phi_d (deg)", {}, {0.0}};
  PlotSeries d, e;
  d.name = "T_a (thesis 0.129 s dashed)";
  e.name = "error";
  d.markers = e.markers = true;
  e.rgb = PlotColour(1);
  for (const core::IlcIteration& it : s.ilc) {
    d.x.push_back(it.iteration);
    d.y.push_back(it.delay_s);
    e.x.push_back(it.iteration);
    e.y.push_back(it.error_deg);
  }
  delay.series.push_back(d);
  error.series.push_back(e);
  return DrawPlots({delay, error}, 2);
}

Image SelectionFigure(const core::SpinSession& s) {
  PlotPanel p{"component count: criteria against K", "K", "criterion", {}, {}};
  PlotSeries aic, bic, caic, bicl;
  aic.name = "AIC";
  bic.name = "BIC";
  caic.name = "CAIC";
  bicl.name = "BIC_lambda";
  int c = 0;
  for (PlotSeries* ser : {&aic, &bic, &caic, &bicl}) {
    ser->rgb = PlotColour(c++);
    ser->markers = true;
  }
  for (const core::CriterionRow& r : s.selection) {
    for (auto [ser, v] : {std::pair{&aic, r.aic}, std::pair{&bic, r.bic}, std::pair{&caic, r.caic}, std::pair{&bicl, r.bic_lambda}}) {
      ser->x.push_back(r.K);
      ser->y.push_back(v);
    }
  }
  p.series = {aic, bic, caic, bicl};
  return DrawPlots({p}, 1, 720, 400);
}

std::string StudyMarkdown(const core::SpinSession& s, const CameraCheck& camera, double seconds,
                          const std::string& command) {
  std::ostringstream md;
  md << "# Hand spinning: the thesis' experiment on the simulated hand\n\n";
  md << "Regenerate with `" << command << "` (" << Num(seconds, 1) << " s). Seed " << s.seed << ", vision back-end `"
     << s.vision_backend << "`, bearing " << (s.params.bearing_friction_Nm > 0 ? "viscous + Coulomb " + Num(s.params.bearing_friction_Nm, 3) + " N m" : std::string("viscous only"))
     << ". Thesis numbers are from seed 001 (Tables 4.1, 5.1, 5.2, Fig. 5.2).\n\n";

  md << "## Demonstrations\n\n";
  md << s.demos.demo_count() << " demonstrations by the scripted expert (kinesthetic-teaching stand-in), "
     << (s.demos.demos.empty() ? 0 : s.demos.demos[0].samples()) << " samples each at 1 kHz, channels `";
  for (size_t c = 0; c < s.demos.channels.size(); ++c) md << (c ? " " : "") << s.demos.channels[c];
  md << "` (rad, N). Thesis: M = 4, T = 3000.\n\n| demo | release speed (deg/s) | disk angle at 3 s (deg) |\n|---|---|---|\n";
  for (size_t m = 0; m < s.demo_outcomes.size(); ++m)
    md << "| " << m + 1 << " | " << Num(s.demo_outcomes[m].release_speed_deg_per_s, 1) << " | "
       << Num(s.demo_outcomes[m].final_deg, 1) << " |\n";
  md << "\n![demonstrations and learned profiles](fig_profiles.png)\n\n";

  if (!s.selection.empty()) {
    md << "## Number of Gaussians\n\nEM on the demonstrations (t + 4 angles + 4 forces) for each K; the thesis chose "
          "K = 5 by BIC_lambda with lambda = 0.01.\n\n| K | log L | AIC | BIC | CAIC | BIC_lambda |\n|---|---|---|---|---|---|\n";
    for (const core::CriterionRow& r : s.selection)
      md << "| " << r.K << " | " << Num(r.loglik, 0) << " | " << Num(r.aic, 0) << " | " << Num(r.bic, 0) << " | "
         << Num(r.caic, 0) << " | " << Num(r.bic_lambda, 0) << " |\n";
    md << "\nChosen K: AIC " << s.chosen_k.aic << ", BIC " << s.chosen_k.bic << ", CAIC " << s.chosen_k.caic
       << ", BIC_lambda " << s.chosen_k.bic_lambda << "; the learners used **K = " << s.K << "** (" << s.k_reason
       << "). The paper's direction-change estimate reads turns of a 3-D hand path and does not apply to joint angles.\n";
    md << "\n![criteria](fig_selection.png)\n\n";
  }
  if (!s.profiles.empty()) {
    md << "| profile | K | chosen by | iterations | fit time (s) |\n|---|---|---|---|---|\n";
    for (const core::LearnedProfile& p : s.profiles)
      md << "| " << p.method << " | " << p.K << " | " << p.k_criterion << " | " << p.iterations << " | " << Num(p.fit_seconds, 3) << " |\n";
    md << "\n";
  }

  md << "## Table 4.1 analogue: spinning without catching\n\n";
  md << "Total disk angle " << (s.params.bearing_friction_Nm > 0 ? "where the disk came to rest" : "at the end of the " + Num(s.params.spin_window_s, 1) + " s profile window")
     << ", " << (s.spin_table.empty() ? 0 : s.spin_table[0].total_deg.size()) << " trials per profile (friction, bearing damping and sensor noise vary).\n\n";
  md << "| profile | median (deg) | max (deg) | min (deg) | thesis median | thesis max | thesis min |\n|---|---|---|---|---|---|---|\n";
  for (const core::SpinRow& r : s.spin_table) {
    const bool has = r.thesis_median_deg > 0;
    md << "| " << r.method << " | " << Num(r.median_deg, 1) << " | " << Num(r.max_deg, 1) << " | " << Num(r.min_deg, 1)
       << " | " << (has ? Num(r.thesis_median_deg, 0) : "–") << " | " << (has ? Num(r.thesis_max_deg, 0) : "–") << " | "
       << (has ? Num(r.thesis_min_deg, 0) : "–") << " |\n";
  }
  md << "\n![spinning](fig_spin.png)\n\n";

  md << "## Fig. 5.2 analogue: learning the catch delay T_a\n\n";
  int settled = -1;
  for (size_t k = 0; k < s.ilc.size(); ++k) {
    bool all = true;
    for (size_t j = k; j < s.ilc.size(); ++j) all = all && std::abs(s.ilc[j].error_deg) < 1.0;
    if (all) {
      settled = static_cast<int>(k);
      break;
    }
  }
  md << "T_a <- T_a + Gamma (phi_final - phi_d) (eq. 5.3 with the convergent sign; as printed it diverges), Gamma = "
     << Num(s.params.ilc.gain_s_per_deg, 4) << " s/deg, at phi_d = " << Num(s.params.ilc.target_deg, 0) << " deg, from T_a = "
     << Num(s.params.ilc.initial_delay_s, 3) << " s, catching with **" << s.catch_profile << "**.\n\n";
  md << "| | ours | thesis |\n|---|---|---|\n| learned T_a (s) | " << Num(s.learned_delay_s, 4) << " | 0.129 |\n"
     << "| iterations until every later error is below 1 deg | " << (settled >= 0 ? std::to_string(settled) : std::string("–"))
     << " | 12 (stopped when T_a no longer changed) |\n\n";
  md << "| iteration | T_a (s) | final angle (deg) | error (deg) |\n|---|---|---|---|\n";
  for (const core::IlcIteration& it : s.ilc)
    md << "| " << it.iteration << " | " << Num(it.delay_s, 4) << " | " << Num(it.final_deg, 2) << " | " << Num(it.error_deg, 2) << " |\n";
  md << "\n![ILC](fig_ilc.png)\n\n";

  auto target_table = [&](const std::vector<core::TargetRow>& rows) {
    md << "| phi_d | average final angle | thesis | average completion time (s) | thesis | mean angle error (deg) | thesis | rms error (deg) |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (const core::TargetRow& r : rows)
      md << "| " << Num(r.target_deg, 0) << " | " << Num(r.mean_final_deg, 2) << " | " << Num(r.thesis_final_deg, 2) << " | "
         << Num(r.mean_time_s, 3) << " | " << Num(r.thesis_time_s, 3) << " | " << Num(r.mean_error_deg, 2) << " | "
         << Num(r.thesis_error_deg, 2) << " | " << Num(r.rms_error_deg, 2) << " |\n";
  };
  md << "## Table 5.1 analogue: nonprehensile spinning with catching\n\n";
  md << "Catching with the learned T_a = " << Num(s.learned_delay_s, 4) << " s, " << (s.catch_table.empty() ? 0 : s.catch_table[0].trials.size())
     << " trials per target; completion time counts from the end of the first grasp until the disk stays still.\n\n";
  target_table(s.catch_table);
  md << "\n## Table 5.2 analogue: finger gaiting\n\nRoll at most " << Num(s.params.gaiting.max_roll_deg, 0)
     << " deg per grasp, release, regrasp; each roll is what the camera says is left.\n\n";
  target_table(s.gaiting_table);
  md << "\n![catching and gaiting](fig_catch.png)\n\n";

  if (camera.available) {
    md << "## Rendered vision\n\nMuJoCo's renderer (OSMesa) through the top camera, OpenCV aruco (DICT_4X4_50, sub-pixel corners) on "
          "each 640x480 frame, in a closed-loop catch at phi_d = "
       << Num(camera.target_deg, 0) << " deg: " << camera.frames << " frames, " << camera.missed << " missed, angle error rms "
       << Num(camera.rms_error_deg, 3) << " deg (max " << Num(camera.max_error_deg, 3) << "), " << Num(camera.ms_per_frame, 1)
       << " ms per frame, disk stopped at " << Num(camera.final_deg, 2) << " deg.\n\n![camera](fig_camera.png)\n";
  }
  return md.str();
}

namespace {

// writes files into one folder (created on first use) and keeps their names
class FolderWriter {
 public:
  explicit FolderWriter(std::string dir) : dir_(std::move(dir)) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) throw core::InputError(dir_, 0, 0, "cannot create the folder: " + ec.message());
  }
  void Text(const std::string& name, const std::string& body) {
    core::WriteFileAtomic(dir_ + "/" + name, body);
    written_.push_back(name);
  }
  void Png(const std::string& name, const Image& image) {
    WritePngAtomic(dir_ + "/" + name, image);
    written_.push_back(name);
  }
  void Table(const std::string& name, const std::vector<std::string>& columns, const Eigen::MatrixXd& rows) {
    core::WriteCsvTable(dir_ + "/" + name, columns, rows);
    written_.push_back(name);
  }
  std::vector<std::string>& written() { return written_; }

 private:
  std::string dir_;
  std::vector<std::string> written_;
};

// a file name from a method or trace name ("GMM+DTW/GMR" -> "GMM_DTW_GMR")
std::string FileSafe(std::string name) {
  for (char& ch : name)
    if (ch == ' ' || ch == '/' || ch == '+') ch = '_';
  return name;
}

void WriteLearning(const core::SpinSession& s, FolderWriter& w) {
  if (!s.selection.empty()) {
    Eigen::MatrixXd rows(s.selection.size(), 6);
    for (size_t i = 0; i < s.selection.size(); ++i) {
      const core::CriterionRow& r = s.selection[i];
      rows.row(i) << r.K, r.loglik, r.aic, r.bic, r.caic, r.bic_lambda;
    }
    w.Table("selection.csv", {"K", "loglik", "aic", "bic", "caic", "bic_lambda"}, rows);
  }
  if (!s.demos.demos.empty()) w.Text("demos.csv", core::FormatDemoSetCsv(s.demos));
  core::CsvWriteOptions single;
  single.demo_column = false;
  for (const core::LearnedProfile& p : s.profiles)
    w.Text("profile_" + FileSafe(p.method) + ".csv", core::FormatDemoSetCsv(core::ProfileTable(p.reference), single));
  w.Png("fig_profiles.png", DemoFigure(s));
  if (!s.selection.empty()) w.Png("fig_selection.png", SelectionFigure(s));
}

}  // namespace

std::vector<std::string> WriteProfiles(const core::SpinSession& s, const std::string& dir) {
  FolderWriter w(dir);
  WriteLearning(s, w);
  return w.written();
}

std::vector<std::string> WriteStudyReport(const core::SpinSession& s, const CameraCheck& camera, double seconds,
                                          const std::string& command, const std::string& dir) {
  FolderWriter w(dir);
  w.Text("report.md", StudyMarkdown(s, camera, seconds, command));
  w.Text("results.json", SessionJson(s, camera, seconds) + "\n");
  {
    std::ostringstream csv;
    csv << "method,trial,total_deg\n";
    for (const core::SpinRow& r : s.spin_table)
      for (size_t i = 0; i < r.total_deg.size(); ++i) csv << r.method << ',' << i << ',' << Exact(r.total_deg[i]) << '\n';
    w.Text("table_4_1.csv", csv.str());
  }
  for (auto [name, table] : {std::pair{"table_5_1.csv", &s.catch_table}, std::pair{"table_5_2.csv", &s.gaiting_table}}) {
    size_t n = 0;
    for (const core::TargetRow& r : *table) n += r.trials.size();
    Eigen::MatrixXd rows(n, 5);
    size_t k = 0;
    for (const core::TargetRow& r : *table)
      for (size_t i = 0; i < r.trials.size(); ++i, ++k)
        rows.row(k) << r.target_deg, static_cast<double>(i), r.trials[i].final_deg, r.trials[i].error_deg,
            r.trials[i].completion_s;
    w.Table(name, {"target_deg", "trial", "final_deg", "error_deg", "time_s"}, rows);
  }
  {
    Eigen::MatrixXd rows(s.ilc.size(), 4);
    for (size_t i = 0; i < s.ilc.size(); ++i)
      rows.row(i) << s.ilc[i].iteration, s.ilc[i].delay_s, s.ilc[i].final_deg, s.ilc[i].error_deg;
    w.Table("ilc.csv", {"iteration", "delay_s", "final_deg", "error_deg"}, rows);
  }
  WriteLearning(s, w);
  // 200 Hz is plenty for the report; `spin run|catch|gaiting --trace` writes the full 1 kHz
  for (const auto& [name, tr] : s.example_traces) w.Text("trace_" + FileSafe(name) + ".csv", TraceCsv(tr, 5));
  w.Png("fig_spin.png", SpinFigure(s));
  w.Png("fig_catch.png", CatchFigure(s));
  w.Png("fig_ilc.png", IlcFigure(s));
  if (camera.available && !camera.filmstrip.empty()) w.Png("fig_camera.png", camera.filmstrip);
  return w.written();
}

}  // namespace hst::spin
