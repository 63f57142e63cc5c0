#include "core/demo_set.h"

namespace hst::core {

int DemoSet::total_samples() const {
  int n = 0;
  for (const Demonstration& d : demos) n += d.samples();
  return n;
}

int DemoSet::ChannelIndex(const std::string& name) const {
  for (int c = 0; c < channel_count(); ++c)
    if (channels[c] == name) return c;
  return -1;
}

Eigen::MatrixXd DemoSet::Stacked() const {
  Eigen::MatrixXd all(total_samples(), 1 + channel_count());
  int row = 0;
  for (const Demonstration& d : demos) {
    all.block(row, 0, d.samples(), 1) = d.input;
    all.block(row, 1, d.samples(), channel_count()) = d.values;
    row += d.samples();
  }
  return all;
}

std::vector<std::string> DemoSet::StackedNames() const {
  std::vector<std::string> names{input_name};
  names.insert(names.end(), channels.begin(), channels.end());
  return names;
}

}  // namespace hst::core
