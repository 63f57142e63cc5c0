#include "devices/replay_device.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/csv_io.h"
#include "core/error.h"

namespace hst::dev {

namespace {

bool Has(const std::vector<std::string>& names, const char* name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string Joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// central differences inside, one-sided at the ends
Eigen::MatrixXd FiniteDifference(const Eigen::VectorXd& t, const Eigen::MatrixXd& p) {
  const Eigen::Index n = t.size();
  Eigen::MatrixXd v(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index a = std::max<Eigen::Index>(0, i - 1), b = std::min(n - 1, i + 1);
    v.row(i) = (p.row(b) - p.row(a)) / (t[b] - t[a]);
  }
  return v;
}

}  // namespace

ReplayTrack LoadReplayTrack(const std::string& path, int demo, const ReplayOptions& options) {
  const std::vector<std::string> header = core::ReadCsvHeader(path);
  if (!Has(header, "x") || !Has(header, "y") || !Has(header, "z")) {
    throw core::InputError(path + ": a replay needs the columns x, y, z (the file has: " + Joined(header) + ")");
  }
  const bool velocities = Has(header, "vx") && Has(header, "vy") && Has(header, "vz");
  const bool buttons = Has(header, "buttons");
  core::CsvReadOptions read;
  if (Has(header, "t")) read.input_column = "t";
  read.channels = {"x", "y", "z"};
  if (velocities) read.channels.insert(read.channels.end(), {"vx", "vy", "vz"});
  if (buttons) read.channels.push_back("buttons");
  std::vector<core::DemoSource> sources;
  const core::DemoSet set = core::ReadDemoSet(path, read, &sources);
  if (demo == 0 && set.demo_count() != 1) {
    throw core::InputError(path + ": holds " + std::to_string(set.demo_count()) +
                           " demos; pick one with replay:<file>#<demo> (1.." + std::to_string(set.demo_count()) + ")");
  }
  if (demo < 0 || demo > set.demo_count()) {
    throw core::InputError(path + ": no demo " + std::to_string(demo) + " (the file holds " +
                           std::to_string(set.demo_count()) + ")");
  }
  const int index = demo == 0 ? 0 : demo - 1;
  const core::Demonstration& d = set.demos[static_cast<std::size_t>(index)];
  const core::DemoSource& source = sources[static_cast<std::size_t>(index)];

  ReplayTrack track;
  track.source = demo == 0 ? path : path + "#" + std::to_string(demo);
  track.t_s = d.input;
  track.p_D_m = d.values.leftCols(3);
  track.v_D_m_per_s = velocities ? Eigen::MatrixXd(d.values.middleCols(3, 3)) : FiniteDifference(d.input, track.p_D_m);
  track.buttons.assign(static_cast<std::size_t>(d.samples()), options.held_button);
  if (buttons) {
    const Eigen::Index column = d.values.cols() - 1;
    for (Eigen::Index i = 0; i < d.values.rows(); ++i) {
      const double b = d.values(i, column);
      if (!(b >= 0.0 && b <= 4294967295.0 && b == std::floor(b))) {
        // the reader keeps rows in file order with no gaps inside a demo
        throw core::InputError(source.file + ":" + std::to_string(source.first_line + static_cast<long>(i)) +
                               ": buttons must be a whole number 0..4294967295, got " + core::FormatNumber(b));
      }
      track.buttons[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(b);
    }
  }
  return track;
}

ReplayDevice::ReplayDevice(ReplayTrack track, const ReplayOptions& options)
    : track_(std::move(track)), options_(options) {
  HST_ASSERT(track_.t_s.size() >= 2 && track_.p_D_m.rows() == track_.t_s.size() &&
             track_.v_D_m_per_s.rows() == track_.t_s.size() &&
             track_.buttons.size() == static_cast<std::size_t>(track_.t_s.size()) &&
             "a replay track needs N >= 2 samples with positions, velocities and buttons for each");
}

bool ReplayDevice::Open(std::string* /*error*/) {
  open_ = true;
  started_ = false;
  finished_ = false;
  cursor_ = 0;
  return true;
}

void ReplayDevice::Close() { open_ = false; }

DeviceSpec ReplayDevice::Spec() const {
  DeviceSpec spec;
  spec.name = "replay of " + track_.source;
  // the simulated Falcon's workspace: recordings come from a Falcon
  spec.workspace_min_D_m = Eigen::Vector3d::Constant(-0.0508);
  spec.workspace_max_D_m = Eigen::Vector3d::Constant(0.0508);
  return spec;
}

void ReplayDevice::BeginTick(double now_s) {
  if (!started_) {
    started_ = true;
    t0_s_ = now_s;
  }
  now_s_ = now_s;
  const Eigen::Index n = track_.t_s.size();
  const double duration = track_.duration_s();
  if (options_.loop) {
    while (now_s_ - t0_s_ >= duration) {
      t0_s_ += duration;
      cursor_ = 0;
    }
  }
  const double local = now_s_ - t0_s_ + track_.t_s[0];
  while (cursor_ + 1 < n && track_.t_s[cursor_ + 1] <= local) ++cursor_;
  finished_ = !options_.loop && local > track_.t_s[n - 1];
}

bool ReplayDevice::Read(DeviceState* state) {
  if (!open_) {
    state->health = DeviceHealth::kClosed;
    return false;
  }
  const Eigen::Index n = track_.t_s.size();
  state->t_s = now_s_;
  state->health = DeviceHealth::kOk;
  state->fault_reason = "";
  if (finished_) {
    state->p_D_m = track_.p_D_m.row(n - 1).transpose();
    state->v_D_m_per_s.setZero();
    state->buttons = 0;
    return true;
  }
  const double local = now_s_ - t0_s_ + track_.t_s[0];
  const Eigen::Index a = cursor_, b = std::min(n - 1, cursor_ + 1);
  const double span = track_.t_s[b] - track_.t_s[a];
  const double f = span > 0.0 ? std::clamp((local - track_.t_s[a]) / span, 0.0, 1.0) : 0.0;
  state->p_D_m = ((1.0 - f) * track_.p_D_m.row(a) + f * track_.p_D_m.row(b)).transpose();
  state->v_D_m_per_s = ((1.0 - f) * track_.v_D_m_per_s.row(a) + f * track_.v_D_m_per_s.row(b)).transpose();
  state->buttons = track_.buttons[static_cast<std::size_t>(a)];
  return true;
}

}  // namespace hst::dev
