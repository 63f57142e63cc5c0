#include "ui/spin_state.h"

#include <algorithm>

namespace hst::ui {

const char* SpinJobName(SpinJob job) {
  switch (job) {
    case SpinJob::kRecordDemos: return "demos";
    case SpinJob::kFit: return "fit";
    case SpinJob::kRun: return "run";
    case SpinJob::kIlc: return "ilc";
    case SpinJob::kCatch: return "catch";
    case SpinJob::kGaiting: return "gaiting";
    case SpinJob::kStudy: return "study";
  }
  return "?";
}

void MergeSpinIntents(const SpinIntents& o, SpinIntents* in) {
  if (o.run) in->run = o.run;
  if (o.method) in->method = o.method;
  if (o.K) in->K = o.K;
  if (o.criterion) in->criterion = o.criterion;
  if (o.demos) in->demos = o.demos;
  if (o.target_deg) in->target_deg = o.target_deg;
  if (o.trials) in->trials = o.trials;
  if (o.tab) in->tab = o.tab;
}

void ApplySpinIntents(const SpinIntents& in, SpinState* s) {
  SpinSettings& g = s->settings;
  // the widgets already limit these; the clamps keep a script or a test honest too
  if (in.method) g.method = std::clamp(*in.method, 0, kSpinMethodCount - 1);
  if (in.K) g.K = std::clamp(*in.K, 0, 30);
  if (in.criterion) g.criterion = *in.criterion;
  if (in.demos) g.demos = std::clamp(*in.demos, 1, 12);
  if (in.target_deg) g.target_deg = std::clamp(*in.target_deg, 30.0, 300.0);
  if (in.trials) g.trials = std::clamp(*in.trials, 1, 20);
  if (in.tab) s->tab = *in.tab;
}

}  // namespace hst::ui
