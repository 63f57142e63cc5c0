// A set of demonstrations of one skill: M demos, each T_m samples of one input column (time in
// seconds, or a step index) and any number of named channels (x,y,z for the Falcon; 4 joint
// angles + 4 fingertip forces for the spinning hand).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hst::core {

// clang-format off
struct Demonstration {
  Eigen::VectorXd input;                 // input column, strictly increasing       (T)
  Eigen::MatrixXd values;                // channel samples, one row per sample     (T x C)
  int samples() const { return static_cast<int>(input.size()); }
};

struct DemoSet {
  std::string input_name = "t";          // name of the input column
  std::vector<std::string> channels;     // channel names, in column order          (C)
  std::vector<Demonstration> demos;      // the demonstrations                      (M)

  int channel_count() const { return static_cast<int>(channels.size()); }
  int demo_count() const { return static_cast<int>(demos.size()); }
  int total_samples() const;             // sum of T_m
  int ChannelIndex(const std::string& name) const;  // -1 when absent

  // every sample of every demo stacked as rows [input, channels...]    (sum T_m x (1 + C))
  Eigen::MatrixXd Stacked() const;
  // names of the stacked columns: input_name, then channels
  std::vector<std::string> StackedNames() const;
};
// clang-format on

}  // namespace hst::core
