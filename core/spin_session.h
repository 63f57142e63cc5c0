// The state of a hand-spinning session as plain structs: the demonstrations, the learned
// profiles, trial traces and the result tables of the thesis (Tables 4.1, 5.1, 5.2, Fig. 5.2).
// The CLI fills and prints these; a panel draws them. No behaviour here beyond small helpers.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "core/catch_delay_ilc.h"
#include "core/demo_set.h"
#include "core/model_selection.h"
#include "core/spin_controller.h"
#include "core/spin_params.h"
#include "core/spin_reference.h"
#include "core/vision_channel.h"

namespace hst::core {

// clang-format off
// one trial at the control rate (or decimated)
struct TrialTrace {
  Eigen::VectorXd t_s;                   // sample times                                 (T)
  Eigen::MatrixXd q_rad;                 // measured joint angles                        (T x 4)
  Eigen::MatrixXd q_ref_rad;             // reference joint angles theta_d               (T x 4)
  Eigen::MatrixXd f_N;                   // measured tip forces fn1 ft1 fn2 ft2          (T x 4)
  Eigen::MatrixXd f_ref_N;               // reference tip forces F_d                     (T x 4)
  Eigen::MatrixXd tau_Nm;                // commanded joint torques                      (T x 4)
  Eigen::VectorXd disk_angle_rad;        // true disk angle, clockwise                   (T)
  Eigen::VectorXd disk_speed_rad_per_s;  // true disk speed                              (T)
  std::vector<HandPhase> phase;          // task phase                                   (T)
  std::vector<VisionFrame> frames;       // every captured vision frame, in capture order
  int samples() const { return static_cast<int>(t_s.size()); }
};

// what a trial achieved
struct TrialOutcome {
  double final_deg = 0.0;                // disk angle at the end of the trial
  double target_deg = 0.0;               // phi_d (0 when spinning without a target)
  double error_deg = 0.0;                // final - target
  double completion_s = 0.0;             // from the end of the first grasp until the disk stays still
  double fire_time_s = 0.0;              // catch trigger time (NaN without a catch)
  double release_speed_deg_per_s = 0.0;  // disk speed when the fingers finished opening
  double peak_speed_deg_per_s = 0.0;
  double peak_torque_Nm = 0.0;           // max |tau|
  double peak_normal_N = 0.0;            // max measured normal tip force
  double max_friction_ratio = 0.0;       // max |ft / fn| while fn > 1 N
  bool finished = false;                 // the task reached its final hold
  bool stable = true;                    // no physics instability was reported
};

// a profile learned from the demonstrations by one method
struct LearnedProfile {
  std::string method;                    // "GMM/GMR", "GMM+DTW/GMR", "HMM/GMRa"
  int K = 0;                             // components (states) used
  std::string k_criterion;               // how K was chosen ("BIC_lambda", "fixed", ...)
  ReferenceProfile reference;            // theta_d(t), F_d(t) for the controller
  Eigen::MatrixXd f_sd_N;                // GMR output standard deviation of the forces  (T x 4)
  Eigen::MatrixXd q_sd_rad;              // ... of the joint angles                      (T x 4)
  int iterations = 0;                    // EM / Baum-Welch iterations
  double fit_seconds = 0.0;
};

// Table 4.1: spinning without catching
struct SpinRow {
  std::string method;                    // profile (or "expert")
  std::vector<double> total_deg;         // one per trial
  double median_deg = 0.0, max_deg = 0.0, min_deg = 0.0;
  double thesis_median_deg = 0.0, thesis_max_deg = 0.0, thesis_min_deg = 0.0;
};

// Tables 5.1 and 5.2: reaching phi_d
struct TargetRow {
  double target_deg = 0.0;
  std::vector<TrialOutcome> trials;
  double mean_final_deg = 0.0;
  double mean_time_s = 0.0;
  double mean_error_deg = 0.0;           // mean |final - target|, the thesis' "mean of angle error"
  double rms_error_deg = 0.0;
  double thesis_final_deg = 0.0, thesis_time_s = 0.0, thesis_error_deg = 0.0;
};

struct SpinSession {
  SpinParams params;
  std::uint64_t seed = 1;
  std::string vision_backend = "truth";  // "truth" (truth + noise) or "rendered" (aruco)
  DemoSet demos;                         // M demos: t -> q11 q12 q21 q22 fn1 ft1 fn2 ft2
  std::vector<SpinTimeline> demo_timelines;   // each demo's phase times
  std::vector<TrialOutcome> demo_outcomes;    // what each demonstration achieved
  std::vector<CriterionRow> selection;   // the GMM component sweep on the demos, every criterion
  ChosenK chosen_k;                      // the K each criterion picks
  int K = 0;                             // the K the learners used
  std::string k_reason;                  // ... and why
  std::vector<LearnedProfile> profiles;
  std::vector<SpinRow> spin_table;       // Table 4.1
  std::string catch_profile;             // the profile used for catching (the fastest)
  std::vector<IlcIteration> ilc;         // Fig. 5.2: T_a and error per iteration
  double learned_delay_s = 0.0;          // T_a after ILC
  std::vector<TargetRow> catch_table;    // Table 5.1
  std::vector<TargetRow> gaiting_table;  // Table 5.2
  std::vector<std::pair<std::string, TrialTrace>> example_traces;  // for plots
};
// clang-format on

// median, max and min of a SpinRow's trials; means of a TargetRow's trials
void Summarize(SpinRow* row);
void Summarize(TargetRow* row);

}  // namespace hst::core
