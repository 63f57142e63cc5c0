// Shared pieces of the `skilltrainer-cli falcon ...` commands (falcon_commands.cpp: codec and
// kinematics diagnostics; falcon_device_commands.cpp: probe and bring-up).
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>

namespace hst::cli::falcon {

// which frame positions and forces are given and printed in
enum class Frame { kProject, kNifalcon };

// "project" or "nifalcon"; anything else is an InputError
Frame ParseFrame(const std::string& text);
const char* FrameName(Frame frame);
// one line per frame, for --help and the human output
const char* FrameDescription(Frame frame);

// "X,Y,Z" -> three numbers; an InputError names the option on bad input
Eigen::Vector3d ParseVector(const std::string& text, const std::string& option);
std::array<long long, 3> ParseIntegers(const std::string& text, const std::string& option);

Eigen::Vector3d PositionToN(const Eigen::Vector3d& p, Frame frame);
Eigen::Vector3d PositionFromN(const Eigen::Vector3d& p_N, Frame frame);
Eigen::Vector3d VectorToN(const Eigen::Vector3d& v, Frame frame);
Eigen::Vector3d VectorFromN(const Eigen::Vector3d& v_N, Frame frame);
// d p / d theta of frame N expressed in `frame` (rows: position axes of that frame)
Eigen::Matrix3d JacobianFromN(const Eigen::Matrix3d& J_N, Frame frame);

nlohmann::json ToJson(const Eigen::Vector3d& v);
nlohmann::json ToJson(const Eigen::Matrix3d& m);  // row by row
Eigen::Vector3d ToVector(const nlohmann::json& j);
std::string Format(const Eigen::Vector3d& v, int decimals = 6);
void PrintJson(const nlohmann::json& j);

// the probe and bring-up subcommands, added under `falcon`
void RegisterFalconDeviceCommands(CLI::App& falcon);

}  // namespace hst::cli::falcon
