// Demonstration CSV (core/csv_io.h): any bytes either parse into a valid demonstration set that
// survives a write/read round trip bit-identically, or give an InputError naming the file.
#include <cmath>

#include "core/csv_io.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using hst::fuzz::Check;

void CheckSet(const hst::core::DemoSet& set, const hst::core::CsvReadOptions& options) {
  Check(!set.demos.empty(), "a parsed set has no demos");
  for (const hst::core::Demonstration& demo : set.demos) {
    Check(demo.values.cols() == set.channel_count(), "a demo's columns differ from the channels");
    Check(demo.input.size() == demo.values.rows(), "a demo's input and values differ in length");
    Check(demo.input.size() >= options.min_samples, "a demo has fewer samples than allowed");
    Check(demo.input.allFinite() && demo.values.allFinite(), "a parsed value is not finite");
    for (Eigen::Index i = 1; i < demo.input.size(); ++i)
      Check(demo.input(i) > demo.input(i - 1), "a demo's input does not increase strictly");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hst;
  core::CsvReadOptions options;
  options.max_line_bytes = 4096;  // small limits, so the fuzzer reaches them
  options.max_file_bytes = 1u << 16;
  options.max_columns = 64;
  core::DemoSet set;
  try {
    set = core::ParseDemoSetCsv(fuzz::AsText(data, size), fuzz::kSourceName, options);
  } catch (const core::InputError& e) {
    fuzz::CheckRejection(e);
    return 0;
  }
  CheckSet(set, options);
  // what the writer makes of it reads back as the same numbers
  core::CsvReadOptions again;
  const core::DemoSet back = core::ParseDemoSetCsv(core::FormatDemoSetCsv(set), fuzz::kSourceName, again);
  Check(back.demos.size() == set.demos.size() && back.channels == set.channels, "round trip changed the set's shape");
  for (std::size_t m = 0; m < set.demos.size(); ++m) {
    Check(back.demos[m].input == set.demos[m].input, "round trip changed an input value");
    Check(back.demos[m].values == set.demos[m].values, "round trip changed a value");
  }
  return 0;
}
