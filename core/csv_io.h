// Demonstration sets in CSV files: one file with a demo id column, or a folder of files.
//
// Format (README "Learning from demonstrations" has the user's version):
//   - comma-separated, UTF-8 (a leading byte-order mark is skipped), LF or CRLF line ends
//   - the first line that is neither blank nor a `#` comment is the header naming every column;
//     names are unique; a column named `demo` or `demo_id` (any case) holds the demo id
//   - the input column (time in seconds or a step index) is the first column that is not the
//     demo id unless chosen by name; it must increase strictly within each demo
//   - every other chosen column is a channel; chosen cells must be finite decimal numbers
//   - a field may be wrapped in double quotes ("" inside stands for one quote); quoted fields
//     may not span lines; spaces and tabs around fields are ignored
//   - with a demo column, the rows of one demo are contiguous and demos keep their file order;
//     without one, the file is a single demo
//   - a folder holds one CSV per demo (or several demos per file with a demo column), read in
//     byte order of their file names (write demo_01.csv, demo_02.csv, ...); names starting with
//     a dot and files not ending in .csv are ignored; all files must have the same columns
// Every error is an InputError naming the file, the 1-based line and the 1-based column (the
// field number, not a character offset) and saying what was wrong. Nothing crashes and nothing
// is silently skipped on hostile input (binary junk, huge lines, UTF-16, bad quotes).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "core/demo_set.h"

namespace hst::core {

// clang-format off
struct CsvReadOptions {
  std::string input_column;                   // name of the input column; empty = the first non-demo column
  std::vector<std::string> channels;          // channels to keep, in this order; empty = every other column
                                              // (the input column, if listed, is skipped)
  bool input_only = false;                    // read the input column alone (values T x 0), e.g. a
                                              // query sequence for GMRa; `channels` must be empty
  int min_samples = 2;                        // fewest samples one demo may have
  std::size_t max_file_bytes = 256u << 20;    // refuse larger files (256 MiB)
  std::size_t max_line_bytes = 1u << 20;      // refuse longer lines (1 MiB): a sign of a non-CSV file
  int max_columns = 10000;                    // refuse lines with more fields (memory stays bounded)
};

// where a demonstration came from, for messages
struct DemoSource {
  std::string label;                          // the demo id in the file, or the file's stem
  std::string file;                           // the file it was read from
  long first_line = 0;                        // line of its first sample (1-based)
};

struct CsvWriteOptions {
  int decimals = -1;                          // digits after the point; -1 = the shortest text that
                                              // reads back bit-identical
  bool demo_column = true;                    // write a leading `demo` column (ids 1..M)
};
// clang-format on

// read a demonstration set from one CSV file or a folder of CSV files
DemoSet ReadDemoSet(const std::string& path, const CsvReadOptions& options = {},
                    std::vector<DemoSource>* sources = nullptr);

// parse CSV text already in memory; `file_name` is used in error messages
DemoSet ParseDemoSetCsv(std::string_view text, const std::string& file_name, const CsvReadOptions& options = {},
                        std::vector<DemoSource>* sources = nullptr);

// the column names of a CSV file's header, as the reader sees them
std::vector<std::string> ReadCsvHeader(const std::string& path);

// CSV text of a demonstration set: [demo,] input, channels...
std::string FormatDemoSetCsv(const DemoSet& set, const CsvWriteOptions& options = {});
// write a demonstration set as one CSV file (atomic)
void WriteDemoSetCsv(const std::string& path, const DemoSet& set, const CsvWriteOptions& options = {});
// write one CSV per demo into `folder` (created if missing) as demo_01.csv, demo_02.csv, ...
void WriteDemoSetFolder(const std::string& folder, const DemoSet& set, CsvWriteOptions options = {});

// write a plain table with a header (atomic); rows (N x names.size())
void WriteCsvTable(const std::string& path, const std::vector<std::string>& names, const Eigen::MatrixXd& rows,
                   int decimals = -1);

// a number as CSV/JSON-safe text: shortest round-trip form when decimals < 0, else fixed
std::string FormatNumber(double value, int decimals = -1);

}  // namespace hst::core
