// Lints the shipped udev rule: syntax a udev parser accepts, the Falcon's IDs, permissions for
// plugdev and the seat user, and a file number that runs before systemd applies uaccess.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <cctype>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "devices/usb_transport.h"

namespace hst::dev {
namespace {

const std::string kRulePath = std::string(HST_ASSETS_DIR) + "/udev/40-novint-falcon.rules";

struct Token {
  std::string key, op, value;
};

// one rule line: comma-separated KEY OP "VALUE" tokens (KEY may carry {attribute}); false on a
// syntax error. Written by hand: GCC 12's <regex> trips -Wmaybe-uninitialized under ASan.
bool ParseRule(const std::string& line, std::vector<Token>* tokens, std::string* error) {
  std::size_t i = 0;
  const auto skip = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  };
  const auto fail = [&](const std::string& what) {
    *error = what + " at column " + std::to_string(i + 1) + ": " + line;
    return false;
  };
  for (;;) {
    skip();
    Token t;
    while (i < line.size() && (std::isupper(static_cast<unsigned char>(line[i])) || line[i] == '_')) t.key += line[i++];
    if (t.key.empty()) return fail("expected a key");
    if (i < line.size() && line[i] == '{') {
      const std::size_t close = line.find('}', i);
      if (close == std::string::npos) return fail("unclosed {");
      t.key += line.substr(i, close - i + 1);
      i = close + 1;
    }
    skip();
    for (const char* op : {"==", "!=", "+=", "-=", ":=", "="}) {
      if (line.compare(i, std::strlen(op), op) == 0) {
        t.op = op;
        i += std::strlen(op);
        break;
      }
    }
    if (t.op.empty()) return fail("expected an operator");
    skip();
    if (i >= line.size() || line[i] != '"') return fail("expected a quoted value");
    const std::size_t end = line.find('"', i + 1);
    if (end == std::string::npos) return fail("unterminated value");
    t.value = line.substr(i + 1, end - i - 1);
    i = end + 1;
    tokens->push_back(t);
    skip();
    if (i == line.size()) return true;
    if (line[i] != ',') return fail("expected ',' between tokens");
    ++i;
  }
}

bool IsOctalMode(const std::string& s) {
  if (s.size() != 4 || s[0] != '0') return false;
  for (char c : s) {
    if (c < '0' || c > '7') return false;
  }
  return true;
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
  EXPECT_TRUE(IsOctalMode(by_key["MODE"].value)) << by_key["MODE"].value;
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
  ASSERT_GT(name.size(), 9u);
  ASSERT_TRUE(std::isdigit(static_cast<unsigned char>(name[0])) && std::isdigit(static_cast<unsigned char>(name[1])) &&
              name[2] == '-' && name.ends_with(".rules"))
      << name;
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
