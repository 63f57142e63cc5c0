#include "app/cli/study_figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ui/image_io.h"
#include "app/osmesa_context.h"
#include "ui/figure_render.h"

namespace hst::cli {

namespace {

constexpr const char* kAxisNames[3] = {"x", "y", "z"};
// eyes open / closed keep their colours in both phases and every gesture
constexpr ImU32 kEyesOpenColor = ui::plot::palette::kBlue;
constexpr ImU32 kEyesClosedColor = ui::plot::palette::kVermillion;

// a y range around the values with room above them for the legend (top right of the plot)
ui::plot::Range RoomForLegend(const std::vector<double>& values, double headroom) {
  double lo = values.empty() ? 0.0 : values.front(), hi = lo;
  for (double v : values) lo = std::min(lo, v), hi = std::max(hi, v);
  const double span = hi - lo > 0 ? hi - lo : 1.0;
  return {lo - 0.05 * span, hi + headroom * span};
}

std::string GestureTitle(const dev::PaperStudy& study, std::size_t gi) {
  return "Gesture " + std::to_string(gi + 1) + " (" + study.gestures[gi].gesture + ")";
}

// Fig. 10, one panel per axis: the GMR mean with its +-2 sigma tube and the Falcon's own path
std::vector<ui::FigureSpec> FalconAlonePanels(const dev::GestureStudy& g, const std::string& title) {
  const core::ReferenceTrajectory& ref = g.falcon_reference;
  const core::Demonstration& falcon = g.falcon_trajectory;
  std::vector<ui::FigureSpec> panels;
  for (int a = 0; a < 3; ++a) {
    ui::FigureSpec f;
    f.title = a == 0 ? title + ": the Falcon alone (PID) along the GMR reproduction" : "";
    f.x = {.label = "time (s)"};
    f.y = {.label = std::string(kAxisNames[a]) + " (mm)"};
    f.legend = a == 0;
    // the Falcon follows closely: the mean is drawn wide underneath so both stay visible
    ui::FigureLine mean{.label = "GMR reproduction", .role = ui::plot::Role::kModel, .thickness = 5.0f};
    ui::FigureBand band{.label = "GMR \u00b12\u03c3", .role = ui::plot::Role::kModel};
    for (int i = 0; i < ref.samples(); ++i) {
      const double t = ref.times_s()[i], mm = 1e3 * ref.positions_m()(i, a);
      mean.x.push_back(t);
      mean.y.push_back(mm);
      if (ref.has_tube()) {
        const double two_sigma_mm = 2e3 * std::sqrt(std::max(0.0, ref.At(t).covariance_m2(a, a)));
        band.x.push_back(t);
        band.lo.push_back(mm - two_sigma_mm);
        band.hi.push_back(mm + two_sigma_mm);
      }
    }
    ui::FigureLine traced{.label = "Falcon under PID alone", .color = ui::plot::palette::kOrange, .thickness = 1.5f};
    for (Eigen::Index i = 0; i < falcon.input.size(); ++i) {
      traced.x.push_back(falcon.input[i]);
      traced.y.push_back(1e3 * falcon.values(i, a));
    }
    if (a == 0) {
      std::vector<double> shown = band.x.empty() ? mean.y : band.hi;
      shown.insert(shown.end(), band.lo.begin(), band.lo.end());
      shown.insert(shown.end(), traced.y.begin(), traced.y.end());
      f.y.range = RoomForLegend(shown, 0.45);
    }
    if (!band.x.empty()) f.bands.push_back(std::move(band));
    f.lines.push_back(std::move(mean));
    f.lines.push_back(std::move(traced));
    panels.push_back(std::move(f));
  }
  return panels;
}

int NoviceCount(const dev::GestureStudy& g) {
  int n = 0;
  for (const dev::NoviceResult& r : g.novices) n = std::max(n, r.novice);
  return n;
}

// Figs. 11-12: per novice, the mean log-likelihood of one phase, eyes open vs eyes closed
ui::FigureSpec NovicePhaseFigure(const dev::GestureStudy& g, const std::string& title, core::SessionPhase phase) {
  ui::FigureSpec f;
  const bool training = phase == core::SessionPhase::kTraining;
  f.title = title + ": novices' log-likelihood, " + (training ? "training (guided)" : "playback (unguided)");
  f.x = {.label = "novice no.", .integer = true};
  f.y = {.label = "mean log-likelihood per point"};
  std::vector<double> shown;
  for (const auto condition : {core::SessionCondition::kEyesOpen, core::SessionCondition::kEyesClosed}) {
    const bool open = condition == core::SessionCondition::kEyesOpen;
    const std::string label = open ? "eyes open" : "eyes closed";
    const ImU32 color = open ? kEyesOpenColor : kEyesClosedColor;
    ui::FigureLine line{.label = label, .color = color};
    for (const dev::NoviceResult& n : g.novices) {
      if (n.condition != condition) continue;
      line.x.push_back(n.novice);
      line.y.push_back(training ? n.training_mean : n.playback_mean);
    }
    shown.insert(shown.end(), line.y.begin(), line.y.end());
    f.markers.push_back({.label = label, .x = line.x, .y = line.y, .color = color,
                         .shape = open ? ui::plot::Marker::kCircle : ui::plot::Marker::kSquare});
    f.lines.push_back(std::move(line));
  }
  if (g.model.expected_loglik_mean) {
    // 2 px on a pixel centre: one row at the full colour, however it is anti-aliased
    f.references.push_back(
        {.label = "expected likelihood (teacher's demos)", .y = *g.model.expected_loglik_mean, .thickness = 2.0f});
    shown.push_back(*g.model.expected_loglik_mean);
  }
  f.y.range = RoomForLegend(shown, 0.35);
  f.x.range = ui::plot::Range{0.6, NoviceCount(g) + 0.4};
  return f;
}

// Tables I-II as bars: K of every run, direction-change estimate beside incremental k-means
ui::FigureSpec SelectionFigure(const dev::GestureStudy& g, const std::string& title) {
  ui::FigureSpec f;
  f.title = title + ": components K per run (Tables I-II)";
  f.x = {.label = "run", .integer = true};
  f.y = {.label = "components K", .integer = true};
  ui::FigureBars direction{.label = "direction-change estimate", .width = 0.38, .color = ui::plot::palette::kBluishGreen,
                           .baseline = 0.0, .alpha = 1.0f};
  ui::FigureBars incremental{.label = "incremental k-means (BIC stop)", .width = 0.38,
                             .color = ui::plot::palette::kReddishPurple, .baseline = 0.0, .alpha = 1.0f};
  int k_max = 1;
  for (const dev::SelectionRun& r : g.runs) {
    ui::FigureBars& bars = r.method == "direction" ? direction : incremental;
    bars.x.push_back(r.run + (r.method == "direction" ? -0.2 : 0.2));
    bars.y.push_back(r.K);
    k_max = std::max(k_max, r.K);
  }
  f.y.range = ui::plot::Range{0.0, k_max * 1.45};
  f.bars.push_back(std::move(direction));
  f.bars.push_back(std::move(incremental));
  return f;
}

}  // namespace

std::vector<StudyFigure> StudyFigures(const dev::PaperStudy& study) {
  std::vector<StudyFigure> figures;
  for (std::size_t gi = 0; gi < study.gestures.size(); ++gi) {
    const dev::GestureStudy& g = study.gestures[gi];
    const std::string title = GestureTitle(study, gi);
    if (!g.falcon_reference.empty())
      figures.push_back({"fig10_falcon_alone_" + g.gesture + ".png",
                         "Fig. 10: the GMR reproduction (\u00b12\u03c3) and the path the Falcon traced under PID alone",
                         gi, FalconAlonePanels(g, title), 960, 900});
    figures.push_back({"fig11_training_" + g.gesture + ".png",
                       "Fig. 11: mean log-likelihood per novice in the training phase, eyes open vs eyes closed",
                       gi, {NovicePhaseFigure(g, title, core::SessionPhase::kTraining)}, 960, 540});
    figures.push_back({"fig12_playback_" + g.gesture + ".png",
                       "Fig. 12: mean log-likelihood per novice in the playback phase, eyes open vs eyes closed",
                       gi, {NovicePhaseFigure(g, title, core::SessionPhase::kPlayback)}, 960, 540});
    figures.push_back({"tables_selection_" + g.gesture + ".png",
                       "Tables I-II: K per run, direction-change estimate vs incremental k-means", gi,
                       {SelectionFigure(g, title)}, 960, 420});
  }
  return figures;
}

WrittenFigures WriteStudyFigures(const std::vector<StudyFigure>& figures, const std::string& out_dir) {
  WrittenFigures result;
  // the figures draw into framebuffer objects: the context's own buffer can stay tiny
  app::OsmesaContext gl;
  std::string error;
  if (!gl.Create(16, 16, &error)) {
    result.error = "no off-screen OpenGL context for the figures: " + error;
    return result;
  }
  for (const StudyFigure& figure : figures) {
    const std::string path = (std::filesystem::path(out_dir) / figure.file).string();
    try {
      const ui::Image image = ui::RenderFigurePanels(figure.panels, figure.width_px, figure.height_px);
      if (!ui::WritePng(path, image, &error)) {
        result.error = error;
        return result;
      }
    } catch (const ui::FigureRenderError& e) {
      result.error = figure.file + ": " + e.what();
      return result;
    }
    result.written.push_back(figure);
  }
  return result;
}

}  // namespace hst::cli
