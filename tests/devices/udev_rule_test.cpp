// Lints the shipped udev rule: syntax a udev parser accepts, the Falcon's IDs, permissions for
// plugdev and the seat user, and a file number that runs before systemd applies uaccess.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "devices/usb_transport.h"

namespace hst::dev {
namespace {

const std::string kRulePath = std::string(HST_ASSETS_DIR) + "/udev/40-novint-falcon.rules";

struct Token {
  std::string key, op, value;
};

// one rule line: comma-separated KEY OP "VALUE" tokens; false on a syntax error
bool ParseRule(const std::string& line, std::vector<Token>* tokens, std::string* error) {
  static const std::regex token(R"re(\s*([A-Z_]+(?:\{[A-Za-z_]+\})?)\s*(==|!=|\+=|-=|:=|=)\s*"([^"]*)"\s*(,|$))re");
  std::size_t pos = 0;
  while (pos < line.size()) {
    std::smatch m;
    const std::string rest = line.substr(pos);
    if (!std::regex_search(rest, m, token, std::regex_constants::match_continuous)) {
      *error = "cannot parse at column " + std::to_string(pos + 1) + ": " + rest;
      return false;
    }
    tokens->push_back({m[1], m[2], m[3]});
    pos += static_cast<std::size_t>(m.length(0));
    if (m[4] == "" && pos < line.size()) {
      *error = "text after the last token";
      return false;
    }
  }
  return !tokens->empty();
}

std::vector<std::string> RuleLines() {
  std::ifstream in(kRulePath);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    lines.push_back(line);
  }
  return lines;
}

TEST(UdevRule, MatchesTheFalconAndGrantsAccess) {
  std::ifstream probe(kRulePath);
  ASSERT_TRUE(probe.good()) << kRulePath;
  const auto lines = RuleLines();
  ASSERT_EQ(lines.size(), 1u);
  std::vector<Token> tokens;
  std::string error;
  ASSERT_TRUE(ParseRule(lines[0], &tokens, &error)) << error;

  std::map<std::string, Token> by_key;
  for (const Token& t : tokens) {
    EXPECT_EQ(by_key.count(t.key), 0u) << "duplicate key " << t.key;
    by_key[t.key] = t;
  }
  const auto expect = [&](const std::string& key, const std::string& op, const std::string& value) {
    ASSERT_EQ(by_key.count(key), 1u) << "missing " << key;
    EXPECT_EQ(by_key[key].op, op) << key;
    EXPECT_EQ(by_key[key].value, value) << key;
  };
  char vid[8], pid[8];
  std::snprintf(vid, sizeof vid, "%04x", kFalconVendorId);  // sysfs spells IDs in lower-case hex
  std::snprintf(pid, sizeof pid, "%04x", kFalconProductId);
  expect("SUBSYSTEM", "==", "usb");
  expect("ATTR{idVendor}", "==", vid);
  expect("ATTR{idProduct}", "==", pid);
  expect("GROUP", "=", "plugdev");
  expect("TAG", "+=", "uaccess");
  ASSERT_EQ(by_key.count("MODE"), 1u);
  EXPECT_TRUE(std::regex_match(by_key["MODE"].value, std::regex("0[0-7]{3}"))) << by_key["MODE"].value;
  const int mode = std::stoi(by_key["MODE"].value, nullptr, 8);
  EXPECT_EQ(mode & 0060, 0060) << "the group must read and write";
  EXPECT_EQ(mode & 0002, 0) << "not world-writable";
  // match keys compare, assignment keys assign
  for (const Token& t : tokens) {
    const bool match = t.key == "SUBSYSTEM" || t.key.rfind("ATTR", 0) == 0 || t.key.rfind("ENV", 0) == 0;
    EXPECT_EQ(match, t.op == "==" || t.op == "!=") << t.key << t.op;
  }
}

TEST(UdevRule, RunsBeforeUaccessIsApplied) {
  const std::string name = kRulePath.substr(kRulePath.find_last_of('/') + 1);
  ASSERT_TRUE(std::regex_match(name, std::regex(R"(\d\d-[a-z0-9-]+\.rules)"))) << name;
  EXPECT_LT(std::stoi(name.substr(0, 2)), 73);
}

TEST(UdevRule, TheLinterRejectsBrokenRules) {
  std::vector<Token> tokens;
  std::string error;
  EXPECT_FALSE(ParseRule(R"(SUBSYSTEM=="usb", ATTR{idVendor}=="0403)", &tokens, &error));
  tokens.clear();
  EXPECT_FALSE(ParseRule(R"(SUBSYSTEM=="usb" ATTR{idVendor}=="0403")", &tokens, &error));
  tokens.clear();
  EXPECT_TRUE(ParseRule(R"(SUBSYSTEM=="usb", MODE="0660")", &tokens, &error)) << error;
}

}  // namespace
}  // namespace hst::dev
