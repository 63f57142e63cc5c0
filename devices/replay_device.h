// Replay: a recording played back as device input, for tests and for instructors to watch a
// demonstration again (device string replay:<file>[#<demo>]).
//
// It reads either a recording of the servo loop (devices/recorder.h: t,x,y,z,vx,vy,vz,fx,fy,fz,
// buttons) or a demonstration set (core/csv_io.h: [demo,]t,x,y,z; pick one demo with #<demo>,
// 1-based). Time zero of the recording is the loop time of the first tick after Open; between
// samples position and velocity are interpolated linearly; a file without velocity columns gets
// finite-difference velocities. Buttons come from the file's `buttons` column, or, without one,
// the record button (0x4, the Falcon's centre button) is held for the whole replay, so an armed
// recorder captures exactly the replayed movement. After the last sample the grip holds still at
// the last position with no button pressed (or the replay starts over, with `loop`).
// Forces written to a replay are accepted and ignored: a recording cannot be pushed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "devices/haptic_device.h"

namespace hst::dev {

// clang-format off
struct ReplayTrack {
  std::string source;                    // the file (and #demo) it came from, for messages
  Eigen::VectorXd t_s;                   // sample times, s, strictly increasing              (N >= 2)
  Eigen::MatrixXd p_D_m;                 // grip positions, device frame, m                   (N x 3)
  Eigen::MatrixXd v_D_m_per_s;           // grip velocities, m/s                              (N x 3)
  std::vector<std::uint32_t> buttons;    // button bits per sample                            (N)
  double duration_s() const { return t_s[t_s.size() - 1] - t_s[0]; }
};

struct ReplayOptions {
  bool loop = false;                     // start over at the end
  std::uint32_t held_button = 0x4;       // held during a replay of a file without a buttons column
};
// clang-format on

// read a recording or a demo set; demo is 1-based (0: the file must hold exactly one demo).
// Throws core::InputError naming the file (and line) when it cannot be replayed
ReplayTrack LoadReplayTrack(const std::string& path, int demo = 0, const ReplayOptions& options = {});

class ReplayDevice : public HapticDevice {
 public:
  explicit ReplayDevice(ReplayTrack track, const ReplayOptions& options = {});

  bool Open(std::string* error) override;
  void Close() override;
  DeviceSpec Spec() const override;
  void BeginTick(double now_s) override;
  bool Read(DeviceState* state) override;
  void WriteForce(const Eigen::Vector3d& /*f_D_N*/) override {}

  const ReplayTrack& track() const { return track_; }
  // the replay has passed its last sample (never with loop)
  bool finished() const { return finished_; }

 private:
  ReplayTrack track_;
  ReplayOptions options_;
  bool open_ = false;
  bool started_ = false;                 // the first tick after Open has fixed time zero
  bool finished_ = false;
  double t0_s_ = 0.0;                    // loop time of the recording's first sample
  double now_s_ = 0.0;                   // loop time of the current tick
  Eigen::Index cursor_ = 0;              // sample at or before the current time
};

}  // namespace hst::dev
