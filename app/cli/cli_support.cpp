#include "app/cli/cli_support.h"

#include <unistd.h>

#include <cstdio>
#include <iostream>

namespace hst::cli {

void AddDataOptions(CLI::App* sub, DataOptions* options, const std::string& name, const std::string& help) {
  sub->add_option(name, options->path, help)->required();
  sub->add_option("--features", options->features,
                  "columns to use as channels, comma-separated (default: all but the demo id and the input)")
      ->delimiter(',');
  sub->add_option("--input", options->input, "the input column (default: the first column that is not the demo id)");
}

core::DemoSet LoadDemoSet(const DataOptions& options, std::vector<core::DemoSource>* sources, int min_samples) {
  core::CsvReadOptions read;
  read.input_column = options.input;
  read.channels = options.features;
  read.min_samples = min_samples;
  return core::ReadDemoSet(options.path, read, sources);
}

void AddPreprocessOptions(CLI::App* sub, core::PreprocessOptions* options) {
  sub->add_option("--resample", options->resample,
                  "resample each demo to T samples evenly spaced in its normalised time (paper: 40; 0 = off)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  sub->add_option("--smooth", options->smooth, "moving-average window W in samples, after resampling (paper: 4; 0 = off)")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  sub->add_option_function<std::string>(
         "--time", [options](const std::string& name) { options->time = core::ParseTimeNormalisation(name); },
         "input after preprocessing: keep (as recorded), unit (normalised time 0..1) or step (index 1..T, the paper's)")
      ->check(CLI::IsMember({"keep", "unit", "step"}))
      ->default_str("keep");
}

Json PreprocessJson(const core::PreprocessOptions& options) {
  return {{"resample", options.resample}, {"smooth", options.smooth}, {"time", core::TimeNormalisationName(options.time)}};
}

void PrintJson(const Json& object) {
  std::cout << object.dump(2) << std::endl;
}

void UsageError(const std::string& option, const std::string& what) { throw CLI::ValidationError(option, what); }

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Progress::Progress(std::string label) : label_(std::move(label)), active_(::isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
  if (active_ && drawn_) std::fprintf(stderr, "\r\033[K");
}

void Progress::Show(const std::string& text) {
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  drawn_ = true;
  std::fprintf(stderr, "\r\033[K%s: %s", label_.c_str(), text.c_str());
  std::fflush(stderr);
}

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

}  // namespace hst::cli

namespace hst::cli {

std::string Short(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

}  // namespace hst::cli
