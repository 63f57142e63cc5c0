// Iterative learning of the catch delay T_a (thesis eq. 5.3, an Arimoto-type update, eq. 5.2).
//
// The thesis prints T_a <- T_a + Gamma (phi_d - phi_final); that update diverges. An overshoot
// (phi_final > phi_d) means the catch fired too late, so the delay assumed in eq. 5.1 must grow
// to fire earlier: T_a <- T_a + Gamma (phi_final - phi_d). With phi_final ~ phi_d + omega (T_true
// - T_a) the error contracts by (1 - Gamma omega) per trial, 0.79 at 209 deg/s and Gamma =
// 0.001 s/deg (docs/spinning.md).
#pragma once

#include <vector>

namespace hst::core {

// clang-format off
struct IlcIteration {
  int iteration = 0;           // k, from 0
  double delay_s = 0.0;        // T_a used in trial k
  double final_deg = 0.0;      // phi_final of trial k
  double error_deg = 0.0;      // phi_final - phi_d
};
// clang-format on

class CatchDelayIlc {
 public:
  CatchDelayIlc(double gain_s_per_deg, double initial_delay_s, double target_deg);

  double delay_s() const { return delay_s_; }  // T_a for the next trial
  double target_deg() const { return target_deg_; }
  // record trial k's final angle and return T_a for trial k + 1
  double Update(double final_deg);
  // the last `window` errors are all within tol_deg
  bool Converged(double tol_deg, int window) const;
  const std::vector<IlcIteration>& history() const { return history_; }

 private:
  double gain_s_per_deg_;
  double delay_s_;
  double target_deg_;
  std::vector<IlcIteration> history_;
};

}  // namespace hst::core
