// skilltrainer-cli falcon encode | decode | ik | fk | torque: the real-Falcon backend's packet
// codec and kinematics, piece by piece, so they can be checked without a device (and compared
// with libnifalcon with --frame nifalcon).
//
// Index of this file:
//   [SECTION] helpers
//   [SECTION] falcon encode
//   [SECTION] falcon decode
//   [SECTION] falcon ik / fk / torque
//   [SECTION] shared helpers (falcon_cli.h)
//   [SECTION] registration
#include <Eigen/LU>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <stdexcept>
#include <vector>

#include "app/cli/commands.h"
#include "app/cli/falcon_cli.h"
#include "core/error.h"
#include "devices/falcon_frames.h"
#include "devices/falcon_kinematics.h"
#include "devices/falcon_packet.h"
#include "devices/ftdi_setup.h"

namespace hst::cli {
namespace falcon {
namespace {

constexpr double kDegPerRad = 57.29577951308232;

// ---------------------------------------------------------------------------------------------
// [SECTION] helpers

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : text) {
    if (c == sep) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  parts.push_back(cur);
  return parts;
}

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

std::vector<std::uint8_t> ParseHex(const std::string& text, int argument) {
  std::string digits;
  for (char c : text) {
    if (c == ' ' || c == ':' || c == '-' || c == '_') continue;
    if (!std::isxdigit(static_cast<unsigned char>(c))) {
      throw core::InputError("packet " + std::to_string(argument) + " ('" + text + "'): '" + std::string(1, c) +
                             "' is not a hex digit");
    }
    digits.push_back(c);
  }
  if (digits.size() % 2 != 0) {
    throw core::InputError("packet " + std::to_string(argument) + " ('" + text + "') has an odd number of hex digits");
  }
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i < digits.size(); i += 2) {
    bytes.push_back(static_cast<std::uint8_t>(std::stoi(digits.substr(i, 2), nullptr, 16)));
  }
  return bytes;
}

std::string Ascii(std::span<const std::uint8_t> bytes) {
  std::string s;
  for (std::uint8_t b : bytes) s.push_back(b >= 0x20 && b < 0x7f ? static_cast<char>(b) : '.');
  return s;
}

nlohmann::json LedNames(std::uint8_t leds) {
  nlohmann::json names = nlohmann::json::array();
  if (leds & dev::kFalconLedRed) names.push_back("red");
  if (leds & dev::kFalconLedGreen) names.push_back("green");
  if (leds & dev::kFalconLedBlue) names.push_back("blue");
  return names;
}

nlohmann::json ButtonNames(std::uint8_t buttons) {
  nlohmann::json names = nlohmann::json::array();
  if (buttons & dev::kFalconButtonPlus) names.push_back("plus");
  if (buttons & dev::kFalconButtonForward) names.push_back("forward");
  if (buttons & dev::kFalconButtonCenter) names.push_back("center");
  if (buttons & dev::kFalconButtonMinus) names.push_back("minus");
  return names;
}

std::string Join(const nlohmann::json& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ",") + n.get<std::string>();
  return s.empty() ? "none" : s;
}

template <typename T>
nlohmann::json Array3(const std::array<T, 3>& a) {
  return nlohmann::json::array({a[0], a[1], a[2]});
}

nlohmann::json CommandsJson(const dev::FalconMotorCommands& m) {
  return {{"commands_requested", ToJson(m.requested)},
          {"commands", Array3(m.command)},
          {"saturated", m.saturated},
          {"rejected", m.rejected},
          {"scale", m.scale}};
}

void PrintCommands(const dev::FalconMotorCommands& m) {
  std::printf("motor commands requested: %s\n", Format(m.requested, 1).c_str());
  std::printf("motor commands sent:      %d %d %d%s\n", m.command[0], m.command[1], m.command[2],
              m.rejected    ? "   (not finite: zero sent)"
              : m.saturated ? "   (scaled down together to fit int16, direction kept)"
                            : "");
}

// the Jacobian at a position of the selected frame; InputError when out of reach
Eigen::Matrix3d JacobianAt(const Eigen::Vector3d& p_N, const std::string& where) {
  Eigen::Matrix3d J;
  if (!dev::FalconJacobian(p_N, &J)) {
    throw core::InputError("position " + where + " is out of the Falcon's reach (or at a singular pose)");
  }
  return J;
}

// ---------------------------------------------------------------------------------------------
// [SECTION] falcon encode

struct EncodeArgs {
  std::string commands, torques, forces, at, leds, frame = "project";
  bool homing = false, json = false;
};

void RunEncode(const EncodeArgs& a) {
  const Frame frame = ParseFrame(a.frame);
  nlohmann::json out;
  dev::FalconMotorCommands m;
  if (!a.commands.empty()) {
    const auto raw = ParseIntegers(a.commands, "--commands");
    m = dev::FalconLimitMotorCommands(Eigen::Vector3d(static_cast<double>(raw[0]), static_cast<double>(raw[1]),
                                                       static_cast<double>(raw[2])));
    out["source"] = "commands";
  } else if (!a.torques.empty()) {
    const Eigen::Vector3d tau = ParseVector(a.torques, "--torques");
    m = dev::FalconMotorCommandsFromTorques(tau);
    out["source"] = "torques";
    out["torques"] = ToJson(tau);
  } else if (!a.forces.empty()) {
    const Eigen::Vector3d f = ParseVector(a.forces, "--forces");
    const Eigen::Vector3d p = ParseVector(a.at, "--at");
    const Eigen::Matrix3d J = JacobianAt(PositionToN(p, frame), a.at);
    const Eigen::Vector3d tau = dev::FalconTorques(J, VectorToN(f, frame));
    m = dev::FalconMotorCommandsFromTorques(tau);
    out["source"] = "forces";
    out["frame"] = FrameName(frame);
    out["force"] = ToJson(f);
    out["position"] = ToJson(p);
    out["torques"] = ToJson(tau);
  } else {
    throw CLI::ValidationError("falcon encode", "give one of --commands, --torques or --forces with --at");
  }

  dev::FalconCommand command;
  command.motor = m.command;
  command.homing_mode = a.homing;
  if (!a.leds.empty()) {
    for (const std::string& raw_name : Split(a.leds, ',')) {
      const std::string name = Trim(raw_name);
      if (name == "red") command.leds |= dev::kFalconLedRed;
      else if (name == "green") command.leds |= dev::kFalconLedGreen;
      else if (name == "blue") command.leds |= dev::kFalconLedBlue;
      else if (!name.empty()) throw core::InputError("--leds: unknown LED '" + name + "' (red, green, blue)");
    }
  }
  const dev::FalconPacket packet = dev::EncodeCommand(command);
  out["hex"] = dev::PacketHex(packet);
  out["ascii"] = Ascii(packet);
  out.update(CommandsJson(m));
  out["leds"] = LedNames(command.leds);
  out["homing"] = command.homing_mode;
  out["units"] = {{"torques", "N·m"}, {"force", "N"}, {"position", "m"}, {"commands", "libnifalcon motor units (-N·m x 10000)"}};
  if (a.json) return PrintJson(out);

  if (out.contains("torques")) std::printf("torques J^T F (N·m):      %s\n", Format(ToVector(out["torques"]), 6).c_str());
  PrintCommands(m);
  std::printf("LEDs: %s   homing mode: %s\n", Join(out["leds"]).c_str(), command.homing_mode ? "on" : "off");
  std::printf("packet: %s   %s\n", out["hex"].get<std::string>().c_str(), out["ascii"].get<std::string>().c_str());
}

// ---------------------------------------------------------------------------------------------
// [SECTION] falcon decode

struct DecodeArgs {
  std::vector<std::string> hex;
  bool host = false, usb = false, json = false;
};

void RunDecode(const DecodeArgs& a) {
  nlohmann::json packets = nlohmann::json::array();
  std::vector<std::uint8_t> stream;
  dev::FalconStreamDecoder decoder;
  for (std::size_t i = 0; i < a.hex.size(); ++i) {
    std::vector<std::uint8_t> bytes = ParseHex(a.hex[i], static_cast<int>(i) + 1);
    if (a.usb) {
      std::vector<std::uint8_t> payload(bytes.size());
      payload.resize(dev::StripFtdiModemStatus(bytes, payload));
      decoder.Feed(payload);
      bytes = payload;
    } else {
      decoder.Feed(bytes);
    }
    stream.insert(stream.end(), bytes.begin(), bytes.end());

    nlohmann::json p = {{"hex", dev::PacketHex(bytes)}, {"ascii", Ascii(bytes)}};
    dev::FalconPacketCheck check;
    if (a.host) {
      dev::FalconCommand c;
      check = dev::DecodeCommand(bytes, &c);
      if (check.ok()) {
        p["commands"] = Array3(c.motor);
        p["leds"] = LedNames(c.leds);
        p["homing"] = c.homing_mode;
      }
    } else {
      dev::FalconReport r;
      check = dev::DecodeReport(bytes, &r);
      if (check.ok()) {
        p["encoders"] = Array3(r.encoders);
        p["homing_status"] = r.homing_status;
        p["homed"] = r.AllHomed();
        p["buttons"] = r.buttons;
        p["button_names"] = ButtonNames(r.buttons);
      }
    }
    p["valid"] = check.ok() && bytes.size() == dev::kFalconPacketSize;
    if (check.ok() && bytes.size() > dev::kFalconPacketSize) {
      p["valid"] = false;
      p["error"] = std::to_string(bytes.size()) + " bytes: more than one packet (see the stream below)";
    } else if (!check.ok()) {
      p["error"] = dev::DescribePacketCheck(check);
      p["error_byte"] = check.byte_index;
    }
    packets.push_back(p);
  }

  // all arguments as one byte stream, as the device's decoder sees it
  nlohmann::json events = nlohmann::json::array();
  dev::FalconStreamEvent e;
  while (!a.host && decoder.Next(&e)) {
    nlohmann::json ev = {{"offset", e.offset}, {"bytes", e.bytes}};
    switch (e.kind) {
      case dev::FalconStreamEvent::Kind::kReport:
        ev["kind"] = "report";
        ev["encoders"] = Array3(e.report.encoders);
        ev["homing_status"] = e.report.homing_status;
        ev["buttons"] = e.report.buttons;
        break;
      case dev::FalconStreamEvent::Kind::kBadFrame:
        ev["kind"] = "bad_frame";
        ev["error"] = dev::DescribePacketCheck(e.check);
        break;
      case dev::FalconStreamEvent::Kind::kSkipped:
        ev["kind"] = "skipped";
        break;
    }
    events.push_back(ev);
  }
  nlohmann::json out = {{"direction", a.host ? "host" : "device"}, {"packets", packets}};
  if (!a.host) {
    out["stream"] = {{"events", events},
                     {"reports", decoder.reports()},
                     {"bad_frames", decoder.bad_frames()},
                     {"skipped_bytes", decoder.skipped_bytes()},
                     {"incomplete_bytes", decoder.buffered()}};
  }
  if (a.json) return PrintJson(out);

  for (std::size_t i = 0; i < packets.size(); ++i) {
    const auto& p = packets[i];
    std::printf("packet %zu: %s  %s\n", i + 1, p["ascii"].get<std::string>().c_str(),
                p["valid"].get<bool>() ? "valid" : ("INVALID: " + p["error"].get<std::string>()).c_str());
    if (p.contains("encoders")) {
      std::printf("  encoders %d %d %d   homing status %d (%s)   buttons %s\n", p["encoders"][0].get<int>(),
                  p["encoders"][1].get<int>(), p["encoders"][2].get<int>(), p["homing_status"].get<int>(),
                  p["homed"].get<bool>() ? "homed" : "not homed", Join(p["button_names"]).c_str());
    }
    if (p.contains("commands")) {
      std::printf("  motor commands %d %d %d   LEDs %s   homing mode %s\n", p["commands"][0].get<int>(),
                  p["commands"][1].get<int>(), p["commands"][2].get<int>(), Join(p["leds"]).c_str(),
                  p["homing"].get<bool>() ? "on" : "off");
    }
  }
  if (!a.host) {
    std::printf("as one stream (%zu bytes):\n", stream.size());
    for (const auto& ev : events) {
      const std::string kind = ev["kind"];
      if (kind == "report") {
        std::printf("  @%-5llu report   encoders %d %d %d\n", ev["offset"].get<unsigned long long>(),
                    ev["encoders"][0].get<int>(), ev["encoders"][1].get<int>(), ev["encoders"][2].get<int>());
      } else if (kind == "bad_frame") {
        std::printf("  @%-5llu bad frame, %llu bytes dropped: %s\n", ev["offset"].get<unsigned long long>(),
                    ev["bytes"].get<unsigned long long>(), ev["error"].get<std::string>().c_str());
      } else {
        std::printf("  @%-5llu skipped %llu bytes to the next '<' (resynchronised)\n",
                    ev["offset"].get<unsigned long long>(), ev["bytes"].get<unsigned long long>());
      }
    }
    if (decoder.buffered() > 0) std::printf("  %zu bytes of an unfinished frame at the end\n", decoder.buffered());
  }
}

// ---------------------------------------------------------------------------------------------
// [SECTION] falcon ik / fk / torque

struct KinematicsArgs {
  std::string position, encoders, force, guess, frame = "project";
  bool json = false;
};

void RunIk(const KinematicsArgs& a) {
  const Frame frame = ParseFrame(a.frame);
  const Eigen::Vector3d p = ParseVector(a.position, "--position");
  const Eigen::Vector3d p_N = PositionToN(p, frame);
  const dev::FalconIk ik = dev::FalconInverseKinematics(p_N);
  nlohmann::json out = {{"frame", FrameName(frame)}, {"position", ToJson(p)}, {"position_nifalcon", ToJson(p_N)},
                        {"reachable", ik.reachable}};
  if (!ik.reachable) {
    if (a.json) PrintJson(out);
    throw core::InputError("--position " + a.position + " is out of the Falcon's reach");
  }
  Eigen::Matrix3d G, J;
  const bool regular = dev::FalconJointJacobian(ik, &G) && dev::FalconJacobian(p_N, &J);
  nlohmann::json arms = nlohmann::json::array();
  std::array<std::int32_t, 3> counts{};
  bool in_range = true;
  for (int i = 0; i < 3; ++i) {
    const auto& q = ik.arm[i];
    arms.push_back({{"theta1", q.theta1_rad}, {"theta2", q.theta2_rad}, {"theta3", q.theta3_rad},
                    {"theta1_deg", q.theta1_rad * kDegPerRad}, {"theta2_deg", q.theta2_rad * kDegPerRad},
                    {"theta3_deg", q.theta3_rad * kDegPerRad}});
    counts[i] = dev::FalconThetaToEncoder(q.theta1_rad);
    in_range = in_range && counts[i] >= -32768 && counts[i] <= 32767;
  }
  out["arms"] = arms;
  out["encoders"] = Array3(counts);
  out["encoders_in_range"] = in_range;
  out["regular"] = regular;
  if (regular) {
    out["jacobian"] = ToJson(JacobianFromN(J, frame));
    out["joint_jacobian"] = ToJson(Eigen::Matrix3d(JacobianFromN(J, frame).inverse()));
  }
  out["units"] = {{"position", "m"}, {"angles", "rad"}, {"jacobian", "m/rad (d position / d theta1)"},
                  {"joint_jacobian", "rad/m (d theta1 / d position)"}};
  if (a.json) return PrintJson(out);

  std::printf("position %s (%s frame, m) = %s (nifalcon frame, m)\n", Format(p).c_str(), FrameName(frame),
              Format(p_N).c_str());
  std::printf("arm   theta1 (motor)   theta2          theta3          encoder\n");
  for (int i = 0; i < 3; ++i) {
    const auto& q = ik.arm[i];
    std::printf("%d     %8.3f deg     %8.3f deg    %8.3f deg    %6d\n", i + 1, q.theta1_rad * kDegPerRad,
                q.theta2_rad * kDegPerRad, q.theta3_rad * kDegPerRad, counts[i]);
  }
  if (!in_range) std::printf("(encoder counts outside int16: the device cannot report this pose)\n");
  if (regular) {
    const Eigen::Matrix3d Jf = JacobianFromN(J, frame);
    std::printf("Jacobian d position / d theta1 (%s frame, m/rad; columns = motors):\n", FrameName(frame));
    for (int r = 0; r < 3; ++r) std::printf("  %10.6f %10.6f %10.6f\n", Jf(r, 0), Jf(r, 1), Jf(r, 2));
  } else {
    std::printf("singular pose: no Jacobian\n");
  }
}

void RunFk(const KinematicsArgs& a) {
  const Frame frame = ParseFrame(a.frame);
  const auto raw = ParseIntegers(a.encoders, "--encoders");
  std::array<std::int16_t, 3> counts{};
  for (int i = 0; i < 3; ++i) {
    if (raw[i] < -32768 || raw[i] > 32767) {
      throw core::InputError("--encoders: " + std::to_string(raw[i]) + " is outside the 16-bit encoder range");
    }
    counts[i] = static_cast<std::int16_t>(raw[i]);
  }
  const Eigen::Vector3d guess_N =
      a.guess.empty() ? dev::kFalconWorkspaceCentre_N_m : PositionToN(ParseVector(a.guess, "--guess"), frame);
  const Eigen::Vector3d theta = dev::FalconEncodersToTheta(counts);
  const dev::FalconFk fk = dev::FalconForwardKinematics(theta, guess_N);
  const Eigen::Vector3d p = PositionFromN(fk.p_N_m, frame);
  nlohmann::json out = {{"frame", FrameName(frame)},
                        {"encoders", Array3(counts)},
                        {"theta1", ToJson(theta)},
                        {"position", ToJson(p)},
                        {"position_nifalcon", ToJson(fk.p_N_m)},
                        {"iterations", fk.iterations},
                        {"converged", fk.converged},
                        {"residual", fk.residual_rad},
                        {"failure", fk.failure},
                        {"units", {{"position", "m"}, {"theta1", "rad"}, {"residual", "rad"}}}};
  if (a.json) {
    PrintJson(out);
  } else {
    std::printf("motor angles %s deg\n", Format(theta * kDegPerRad, 3).c_str());
    std::printf("position %s (%s frame, m)%s\n", Format(p).c_str(), FrameName(frame),
                fk.converged ? "" : "   (last iterate, NOT converged)");
    std::printf("Newton iterations %d, converged %s, residual %.3g rad\n", fk.iterations, fk.converged ? "yes" : "no",
                fk.residual_rad);
  }
  if (!fk.converged) {
    throw core::InputError("--encoders " + a.encoders + ": forward kinematics did not converge (" + fk.failure +
                           "); these counts are not a pose of the Falcon");
  }
}

void RunTorque(const KinematicsArgs& a) {
  const Frame frame = ParseFrame(a.frame);
  const Eigen::Vector3d p = ParseVector(a.position, "--position");
  const Eigen::Vector3d f = ParseVector(a.force, "--force");
  const Eigen::Matrix3d J = JacobianAt(PositionToN(p, frame), a.position);
  const Eigen::Vector3d tau = dev::FalconTorques(J, VectorToN(f, frame));
  const dev::FalconMotorCommands m = dev::FalconMotorCommandsFromTorques(tau);
  nlohmann::json out = {{"frame", FrameName(frame)}, {"position", ToJson(p)}, {"force", ToJson(f)},
                        {"torques", ToJson(tau)}, {"jacobian", ToJson(JacobianFromN(J, frame))}};
  out.update(CommandsJson(m));
  out["units"] = {{"position", "m"}, {"force", "N"}, {"torques", "N·m"}, {"jacobian", "m/rad"},
                  {"commands", "libnifalcon motor units (-N·m x 10000)"}};
  if (a.json) return PrintJson(out);
  std::printf("force %s N at %s m (%s frame)\n", Format(f, 3).c_str(), Format(p).c_str(), FrameName(frame));
  std::printf("torques J^T F (N·m):      %s\n", Format(tau).c_str());
  PrintCommands(m);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// [SECTION] shared helpers (falcon_cli.h)

Frame ParseFrame(const std::string& text) {
  if (text == "project") return Frame::kProject;
  if (text == "nifalcon") return Frame::kNifalcon;
  throw core::InputError("--frame: unknown frame '" + text + "' (project or nifalcon)");
}

const char* FrameName(Frame frame) { return frame == Frame::kProject ? "project" : "nifalcon"; }

const char* FrameDescription(Frame frame) {
  return frame == Frame::kProject
             ? "project: metres, x toward the user, y right, z up, origin at the workspace centre (CHAI3D convention)"
             : "nifalcon: libnifalcon's kinematics frame, metres, x right, y up, z toward the user, origin at the leg "
               "bases; the workspace centre is at z = 0.120";
}

Eigen::Vector3d ParseVector(const std::string& text, const std::string& option) {
  const auto parts = Split(text, ',');
  if (parts.size() != 3) throw core::InputError(option + " expects three comma-separated numbers, got '" + text + "'");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    const std::string s = Trim(parts[static_cast<std::size_t>(i)]);
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (s.empty() || used != s.size() || !std::isfinite(x)) {
      throw core::InputError(option + ": '" + s + "' is not a finite number (in '" + text + "')");
    }
    v[i] = x;
  }
  return v;
}

std::array<long long, 3> ParseIntegers(const std::string& text, const std::string& option) {
  const auto parts = Split(text, ',');
  if (parts.size() != 3) throw core::InputError(option + " expects three comma-separated integers, got '" + text + "'");
  std::array<long long, 3> v{};
  for (int i = 0; i < 3; ++i) {
    const std::string s = Trim(parts[static_cast<std::size_t>(i)]);
    std::size_t used = 0;
    try {
      v[static_cast<std::size_t>(i)] = std::stoll(s, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (s.empty() || used != s.size()) throw core::InputError(option + ": '" + s + "' is not an integer (in '" + text + "')");
  }
  return v;
}

Eigen::Vector3d PositionToN(const Eigen::Vector3d& p, Frame frame) {
  return frame == Frame::kProject ? dev::FalconPositionDToN(p) : p;
}
Eigen::Vector3d PositionFromN(const Eigen::Vector3d& p_N, Frame frame) {
  return frame == Frame::kProject ? dev::FalconPositionNToD(p_N) : p_N;
}
Eigen::Vector3d VectorToN(const Eigen::Vector3d& v, Frame frame) {
  return frame == Frame::kProject ? dev::FalconVectorDToN(v) : v;
}
Eigen::Vector3d VectorFromN(const Eigen::Vector3d& v_N, Frame frame) {
  return frame == Frame::kProject ? dev::FalconVectorNToD(v_N) : v_N;
}
Eigen::Matrix3d JacobianFromN(const Eigen::Matrix3d& J_N, Frame frame) {
  Eigen::Matrix3d J;
  for (int c = 0; c < 3; ++c) J.col(c) = VectorFromN(J_N.col(c), frame);
  return J;
}

nlohmann::json ToJson(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

nlohmann::json ToJson(const Eigen::Matrix3d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return rows;
}

Eigen::Vector3d ToVector(const nlohmann::json& j) { return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()}; }

std::string Format(const Eigen::Vector3d& v, int decimals) {
  char text[128];
  std::snprintf(text, sizeof text, "%.*f %.*f %.*f", decimals, v.x(), decimals, v.y(), decimals, v.z());
  return text;
}

void PrintJson(const nlohmann::json& j) { std::printf("%s\n", j.dump(2).c_str()); }

}  // namespace falcon

// ---------------------------------------------------------------------------------------------
// [SECTION] registration

void RegisterFalconCommands(CLI::App& app) {
  using namespace falcon;
  CLI::App* group = app.add_subcommand("falcon", "Real Novint Falcon: packet codec, kinematics, probe and bring-up");
  group->require_subcommand(1);
  const std::string frame_help = std::string("frame of positions and forces: ") + FrameDescription(Frame::kProject) +
                                 "; " + FrameDescription(Frame::kNifalcon);

  auto enc = std::make_shared<EncodeArgs>();
  CLI::App* encode = group->add_subcommand("encode", "the 16-byte packet the backend would send");
  auto* commands = encode->add_option("--commands", enc->commands, "raw motor command values A,B,C (clamped to int16 keeping direction)");
  auto* torques = encode->add_option("--torques", enc->torques, "motor torques A,B,C in N·m (command = -torque x 10000)");
  auto* forces = encode->add_option("--forces", enc->forces, "grip force FX,FY,FZ in N (needs --at)");
  auto* at = encode->add_option("--at", enc->at, "grip position X,Y,Z in m where the force applies");
  commands->excludes(torques)->excludes(forces);
  torques->excludes(forces);
  forces->needs(at);
  at->needs(forces);
  encode->add_option("--leds", enc->leds, "LEDs to light: any of red,green,blue");
  encode->add_flag("--homing", enc->homing, "set the homing-mode bit");
  encode->add_option("--frame", enc->frame, frame_help)->capture_default_str();
  encode->add_flag("--json", enc->json, "print one JSON object");
  encode->callback([enc] { RunEncode(*enc); });

  auto dec = std::make_shared<DecodeArgs>();
  CLI::App* decode = group->add_subcommand("decode", "decode packets (device replies by default) and show stream resynchronisation");
  decode->add_option("hex", dec->hex, "packets as hex, e.g. 3c41414141414141414141414141413e")->required();
  decode->add_flag("--host", dec->host, "decode host->device command packets instead");
  decode->add_flag("--usb", dec->usb, "each HEX is a raw USB read: strip the 2 FTDI status bytes per 64 bytes");
  decode->add_flag("--json", dec->json, "print one JSON object");
  decode->callback([dec] { RunDecode(*dec); });

  auto ikargs = std::make_shared<KinematicsArgs>();
  CLI::App* ik = group->add_subcommand("ik", "inverse kinematics: joint angles, encoder counts and Jacobian at a position");
  ik->add_option("--position", ikargs->position, "grip position X,Y,Z in m")->required();
  ik->add_option("--frame", ikargs->frame, frame_help)->capture_default_str();
  ik->add_flag("--json", ikargs->json, "print one JSON object");
  ik->callback([ikargs] { RunIk(*ikargs); });

  auto fkargs = std::make_shared<KinematicsArgs>();
  CLI::App* fk = group->add_subcommand("fk", "forward kinematics: position from encoder counts, with convergence");
  fk->add_option("--encoders", fkargs->encoders, "encoder counts A,B,C")->required();
  fk->add_option("--guess", fkargs->guess, "start point X,Y,Z in m (default: the workspace centre)");
  fk->add_option("--frame", fkargs->frame, frame_help)->capture_default_str();
  fk->add_flag("--json", fkargs->json, "print one JSON object");
  fk->callback([fkargs] { RunFk(*fkargs); });

  auto tqargs = std::make_shared<KinematicsArgs>();
  CLI::App* torque = group->add_subcommand("torque", "motor torques J^T F and motor commands for a force at a position");
  torque->add_option("--position", tqargs->position, "grip position X,Y,Z in m")->required();
  torque->add_option("--force", tqargs->force, "grip force FX,FY,FZ in N")->required();
  torque->add_option("--frame", tqargs->frame, frame_help)->capture_default_str();
  torque->add_flag("--json", tqargs->json, "print one JSON object");
  torque->callback([tqargs] { RunTorque(*tqargs); });

  RegisterFalconDeviceCommands(*group);
}

}  // namespace hst::cli
