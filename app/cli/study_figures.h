// The study report's figures (skilltrainer-cli study paper): the paper's Fig. 10 (the Falcon alone
// along the GMR reproduction), Figs. 11-12 (novices' log-likelihood, eyes open vs eyes closed, in
// the training and the playback phase) and Tables I-II as a chart, each as a FigureSpec rendered
// off-screen by the app's plot widget on an OSMesa context and written as PNG.
#pragma once

#include <string>
#include <vector>

#include "devices/paper_study.h"
#include "ui/figure.h"

namespace hst::cli {

// clang-format off
struct StudyFigure {
  std::string file;                          // PNG file name inside the report folder
  std::string caption;                       // one line for summary.md
  std::size_t gesture = 0;                   // index into PaperStudy::gestures
  std::vector<ui::FigureSpec> panels;        // stacked top to bottom
  int width_px = 960, height_px = 540;
};

struct WrittenFigures {
  std::vector<StudyFigure> written;          // in the order of StudyFigures (panels kept)
  std::string error;                         // why the rest were not written; empty = all were
};
// clang-format on

// every figure of the report, per gesture: fig10_falcon_alone_<g>.png, fig11_training_<g>.png,
// fig12_playback_<g>.png, tables_selection_<g>.png
std::vector<StudyFigure> StudyFigures(const dev::PaperStudy& study);

// render the figures on an OSMesa context of their own and write them into out_dir; stops at the
// first failure (no OSMesa, a GL error, a file that cannot be written) and says why
WrittenFigures WriteStudyFigures(const std::vector<StudyFigure>& figures, const std::string& out_dir);

}  // namespace hst::cli
