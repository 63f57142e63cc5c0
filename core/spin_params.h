// Every task parameter of the hand-spinning experiment in one place: controller gains, the
// scripted expert's timeline and style, vision, catching, iterative learning, finger gaiting and
// trial-to-trial variability. The physical model (geometry, masses, contact) lives in
// assets/spinning/hand_disk.xml and is read back from the compiled model; the one exception is
// the bearing's Coulomb friction, a run-time choice (see bearing_friction_Nm).
//
// Defaults are the values of docs/spinning.md's feasibility model and of the thesis (seed 001).
#pragma once

namespace hst::core {

// clang-format off
// PD + J^T feed-forward law (thesis eq. 4.1); the thesis' own gains are in its hardware units
struct ControlGains {
  double kp_Nm_per_rad = 15.0;          // K_P, every joint
  double kd_Nm_s_per_rad = 0.25;        // K_D, every joint
  double torque_limit_Nm = 3.0;         // motor saturation, the MJCF ctrlrange
};

// phase boundaries of one spinning motion, seconds from the start of the trial
struct SpinTimeline {
  double grasp_start_s = 0.20;          // close radially from the open pose
  double squeeze_start_s = 0.45;        // ramp the normal force in (after contact)
  double squeeze_end_s = 0.55;          //   ... full squeeze reached
  double windup_start_s = 0.60;         // pre-motion: roll the disk counter-clockwise
  double windup_end_s = 1.60;           //   ... wound up; hold until the spin
  double spin_start_s = 1.75;           // impulsive spin: speed ramp
  double release_start_s = 2.05;        // open while keeping rim speed
  double return_start_s = 2.09;         // quintic move to the catch-ready pose
  double return_end_s = 2.29;           //   ... ready; a catch may fire from here on
  double end_s = 3.0;                   // end of the demonstration window (T = 3000 at 1 kHz)
};

// the scripted expert's nominal motion (kinesthetic-teaching stand-in)
struct ExpertMotion {
  double open_clearance_m = 0.015;      // tip gap to the rim in the open and catch-ready poses
  double grasp_depth_m = 0.0005;        // position target this far inside the rim while grasping
  double squeeze_N = 12.0;              // normal force per tip during the manipulation
  double windup_deg = -29.0;            // pre-motion disk angle (negative = counter-clockwise)
  double spin_speed_deg_per_s = 213.0;  // disk speed at the end of the impulsive spin
  double catch_offset_deg = 15.0;       // catch-ready tips turned this far ccw from horizontal
  double squeeze_gate_s = 0.02;         // normal force ramps in over this after first touch
};

// demonstration-to-demonstration variability of the expert (standard deviations)
struct ExpertVariability {
  double windup_sd_deg = 0.8;           // wind-up angle
  double speed_sd_rel = 0.025;          // spin speed, relative
  double spin_shift_sd_s = 0.025;       // spin start time shift (release follows)
  double windup_duration_sd_rel = 0.06; // pre-motion duration, relative
  double spin_duration_sd_rel = 0.06;   // speed-ramp duration, relative
  double squeeze_sd_N = 0.6;            // squeeze force
};

// the top camera and its processing
struct VisionParams {
  double rate_Hz = 12.5;                // frame rate (thesis T_v = 80 ms)
  double latency_s = 0.08;              // capture to result
  double noise_sd_deg = 0.15;           // truth back-end: measured aruco rms on rendered frames
  int width_px = 640;                   // rendered back-end frame size (MJCF offwidth)
  int height_px = 480;
};

// vision-triggered dynamic catching (thesis ch. 5, eq. 5.1)
struct CatchParams {
  double vision_delay_s = 0.08;         // T_v in eq. 5.1
  double close_time_s = 0.12;           // closing move duration
  double arm_after_release_s = 0.06;    // the trigger is armed this long after the tips let go
  double close_depth_m = 0.002;         // closing target inside the rim
  double squeeze_N = 10.0;              // normal force ramped in after each tip touches
  double squeeze_ramp_s = 0.02;
  double freeze_after_contact_s = 0.075;// then freeze the joint targets and raise K_D
  double hold_kd_scale = 6.0;           // K_D multiplier while holding the caught disk
  int fit_frames = 4;                   // frames in the line fit of eq. 5.1's interpolation
  double nominal_speed_deg_per_s = 209.0; // omega while fewer than two frames are in (thesis value)
  double settle_speed_deg_per_s = 2.0;  // the disk counts as stopped below this
  double settle_time_s = 0.2;           //   ... for this long
};

// iterative learning of T_a (eq. 5.3, with the convergent sign)
struct IlcParams {
  double gain_s_per_deg = 0.001;        // Gamma
  double initial_delay_s = 0.05;        // T_a at iteration 0
  double target_deg = 90.0;             // the thesis learned at phi_d = 90 deg
  int iterations = 20;
};

// the classical regrasping baseline (thesis Table 5.2)
struct GaitingParams {
  double max_roll_deg = 25.0;           // one force-closure roll (thesis: ~25 deg)
  double grasp_time_s = 0.22;           // close radially
  double squeeze_time_s = 0.10;         // ramp the normal force in
  double roll_base_s = 0.30;            // roll duration = base + per_deg * angle
  double roll_per_deg_s = 0.03;
  double release_time_s = 0.12;         // open radially
  double return_time_s = 0.30;          // back to the next grasp pose
  double tolerance_deg = 0.3;           // stop when the remaining angle is below this
  double squeeze_N = 10.0;
};

// trial-to-trial variation of the simulated world (standard deviations), so 10 trials differ
struct TrialVariability {
  double tip_friction_sd_rel = 0.04;    // fingertip friction coefficient
  double bearing_damping_sd_rel = 0.10; // disk bearing damping
  double force_noise_sd_N = 0.05;       // fingertip force sensor noise
  double encoder_noise_sd_rad = 2e-5;   // joint encoders (~ thesis 512 ppr x 84:1 x 4)
};

struct SpinParams {
  ControlGains gains;
  SpinTimeline timeline;
  ExpertMotion expert;
  ExpertVariability demo_variability;
  VisionParams vision;
  CatchParams catching;
  IlcParams ilc;
  GaitingParams gaiting;
  TrialVariability trial_variability;
  // Coulomb friction of the disk bearing, N m. Default 0: viscous damping only, so the disk
  // coasts at nearly constant speed as eq. 5.1 assumes and a T_a learned at 90 deg carries over
  // to 120 and 180 deg (the thesis' protocol). 0.1 makes the disk stop by itself near 214 deg but
  // makes the learned T_a depend on phi_d.
  double bearing_friction_Nm = 0.0;
  double spin_window_s = 3.0;           // Table 4.1: total angle at the end of this window
  double touch_threshold_N = 0.3;       // a tip "feels" contact above this touch reading
};
// clang-format on

}  // namespace hst::core
