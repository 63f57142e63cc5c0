// Helpers every subcommand shares: reading a demonstration set from the common options, printing
// the one --json object, and progress on a terminal.
#pragma once

#include <CLI/CLI.hpp>
#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/csv_io.h"
#include "core/demo_set.h"
#include "core/preprocess.h"

namespace hst::cli {

using Json = nlohmann::json;

// the options naming a demonstration set and its columns
struct DataOptions {
  std::string path;                   // a CSV file or a folder of CSV files
  std::vector<std::string> features;  // channels to use; empty = every column but the demo id and input
  std::string input;                  // input column; empty = the first column that is not the demo id
};

// DATA as a positional argument (named `name`), plus --features and --input
void AddDataOptions(CLI::App* sub, DataOptions* options, const std::string& name = "DATA",
                    const std::string& help = "demonstrations: a CSV file with a demo column, or a folder of CSV files");

// read the set the options name; min_samples per demo
core::DemoSet LoadDemoSet(const DataOptions& options, std::vector<core::DemoSource>* sources = nullptr,
                          int min_samples = 2);

// --resample T, --smooth W, --time keep|unit|step
void AddPreprocessOptions(CLI::App* sub, core::PreprocessOptions* options);

// JSON of preprocessing settings: {"resample", "smooth", "time"}
Json PreprocessJson(const core::PreprocessOptions& options);

// print one JSON object on stdout (doubles in their exact shortest form)
void PrintJson(const Json& object);

// a usage error found after parsing (exit code 2), e.g. a value of the wrong form
[[noreturn]] void UsageError(const std::string& option, const std::string& what);

// seconds since `start`
double SecondsSince(std::chrono::steady_clock::time_point start);

// a one-line progress indicator on stderr, shown only when stderr is a terminal
class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();  // clears the line
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // show `text` after the label; redraws at most every 100 ms
  void Show(const std::string& text);
  bool active() const { return active_; }

 private:
  std::string label_;
  bool active_ = false;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_;
};

// "1.23" with a fixed number of decimals, for human-readable reports
std::string Fixed(double value, int decimals);
// a number with 6 significant digits, for human-readable reports ("0.0123457", "1.5e-09")
std::string Short(double value);

}  // namespace hst::cli
