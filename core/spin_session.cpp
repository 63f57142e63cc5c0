#include "core/spin_session.h"

#include <algorithm>
#include <cmath>

namespace hst::core {

void Summarize(SpinRow* row) {
  if (row->total_deg.empty()) return;
  std::vector<double> v = row->total_deg;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  row->median_deg = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  row->min_deg = v.front();
  row->max_deg = v.back();
}

void Summarize(TargetRow* row) {
  if (row->trials.empty()) return;
  double final_sum = 0, time_sum = 0, abs_sum = 0, sq_sum = 0;
  for (const TrialOutcome& t : row->trials) {
    final_sum += t.final_deg;
    time_sum += t.completion_s;
    abs_sum += std::abs(t.error_deg);
    sq_sum += t.error_deg * t.error_deg;
  }
  const double n = static_cast<double>(row->trials.size());
  row->mean_final_deg = final_sum / n;
  row->mean_time_s = time_sum / n;
  row->mean_error_deg = abs_sum / n;
  row->rms_error_deg = std::sqrt(sq_sum / n);
}

}  // namespace hst::core
