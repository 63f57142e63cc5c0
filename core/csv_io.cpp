#include "core/csv_io.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/printable_text.h"

namespace hst::core {

namespace {

namespace fs = std::filesystem;

//---------------- text helpers ----------------

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsBlank(s.back())) s.remove_suffix(1);
  return s;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

// a cell's text made safe to print: at most 40 characters, control and non-ASCII bytes escaped
std::string Shown(std::string_view s) { return "'" + PrintableText(s, 40) + "'"; }

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// `demo` or `demo_id` in any case
bool IsDemoColumn(const std::string& name) {
  const std::string lower = Lower(name);
  return lower == "demo" || lower == "demo_id";
}

enum class NumberStatus { kOk, kEmpty, kNotNumber, kNotFinite, kOutOfRange };

// a decimal number in C locale; a leading '+' is allowed, hex and trailing text are not
NumberStatus ParseNumber(std::string_view s, double* value) {
  if (s.empty()) return NumberStatus::kEmpty;
  std::string_view digits = s;
  if (digits.front() == '+') {
    digits.remove_prefix(1);
    if (digits.empty() || digits.front() == '+' || digits.front() == '-') return NumberStatus::kNotNumber;
  }
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), *value,
                                         std::chars_format::general);
  if (ec == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (ec != std::errc() || end != digits.data() + digits.size()) return NumberStatus::kNotNumber;
  if (!std::isfinite(*value)) return NumberStatus::kNotFinite;
  return NumberStatus::kOk;
}

//---------------- lines and fields ----------------

// walks the text line by line, tracking 1-based line numbers and rejecting binary data
class LineReader {
 public:
  LineReader(std::string_view text, const std::string& file, std::size_t max_line_bytes)
      : text_(text), file_(file), max_line_(max_line_bytes) {}

  // the next line without its end-of-line bytes; false at the end of the text
  bool Next(std::string_view* line) {
    if (pos_ >= text_.size()) return false;
    ++line_number_;
    const std::size_t end = text_.find('\n', pos_);
    const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
    if (stop - pos_ > max_line_)
      throw InputError(file_, line_number_, 0,
                       "line is longer than " + std::to_string(max_line_) + " bytes: this does not look like a CSV file");
    *line = text_.substr(pos_, stop - pos_);
    pos_ = end == std::string_view::npos ? text_.size() : end + 1;
    if (!line->empty() && line->back() == '\r') line->remove_suffix(1);
    return true;
  }
  long line_number() const { return line_number_; }

 private:
  std::string_view text_;
  const std::string& file_;
  std::size_t max_line_;
  std::size_t pos_ = 0;
  long line_number_ = 0;
};

// split one line into fields (see the format in csv_io.h); reuses the strings in *fields
void SplitFields(std::string_view line, const std::string& file, long line_number, int max_fields,
                 std::vector<std::string>* fields) {
  std::size_t count = 0;
  std::size_t i = 0;
  const auto fail = [&](const std::string& what) {
    throw InputError(file, line_number, static_cast<long>(count + 1), what);
  };
  for (;;) {
    if (count >= static_cast<std::size_t>(max_fields))
      fail("more than " + std::to_string(max_fields) + " fields in one line: this does not look like a demonstration CSV file");
    if (fields->size() <= count) fields->emplace_back();
    std::string& field = (*fields)[count];
    field.clear();
    while (i < line.size() && IsBlank(line[i])) ++i;
    if (i < line.size() && line[i] == '"') {
      // quoted: up to the closing quote, "" standing for one quote
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        field += line[i++];
      }
      if (!closed) fail("unterminated quoted field (a quoted field must end on the same line)");
      while (i < line.size() && IsBlank(line[i])) ++i;
      if (i < line.size() && line[i] != ',') fail("text after the closing quote of a field");
    } else {
      const std::size_t start = i;
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') fail("stray double quote inside an unquoted field");
        ++i;
      }
      field.assign(Trim(line.substr(start, i - start)));
    }
    // control bytes mean binary data or a broken encoding, never a value
    for (const char c : field) {
      const auto u = static_cast<unsigned char>(c);
      if (u == 0) fail("NUL byte: this is a binary file, not a text CSV file");
      if (u < 0x20 && c != '\t') fail("control character " + Shown(std::string_view(&c, 1)) + " in a field");
    }
    ++count;
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  fields->resize(count);
}

bool IsSkippable(std::string_view line) {
  const std::string_view t = Trim(line);
  return t.empty() || t.front() == '#';
}

//---------------- one file ----------------

struct ParsedFile {
  DemoSet set;
  std::vector<DemoSource> sources;
  std::vector<std::string> value_columns;  // every non-demo column of the header, in file order
};

ParsedFile ParseFile(std::string_view text, const std::string& file, const CsvReadOptions& options,
                     const std::string& stem) {
  // encodings: skip a UTF-8 byte-order mark, refuse UTF-16/32 with a useful message
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  if (text.size() >= 2 && (text.substr(0, 2) == "\xFF\xFE" || text.substr(0, 2) == "\xFE\xFF"))
    throw InputError(file, 1, 1, "UTF-16 text is not supported: save the file as UTF-8");

  LineReader lines(text, file, options.max_line_bytes);
  std::vector<std::string> fields;
  std::string_view line;

  // header: the first line that is neither blank nor a comment
  bool have_header = false;
  while (lines.Next(&line)) {
    if (IsSkippable(line)) continue;
    have_header = true;
    break;
  }
  if (!have_header) throw InputError(file, 0, 0, "empty file: expected a header row naming the columns (e.g. t,x,y,z)");
  const long header_line = lines.line_number();
  SplitFields(line, file, header_line, options.max_columns, &fields);
  const std::vector<std::string> header = fields;
  const int columns = static_cast<int>(header.size());

  if (columns == 1) {
    for (const char sep : {';', '\t', '|'})
      if (header[0].find(sep) != std::string::npos)
        throw InputError(file, header_line, 1,
                         std::string("only comma-separated files are read; the header looks separated by '") +
                             (sep == '\t' ? "\\t" : std::string(1, sep)) + "'");
  }
  bool all_numbers = true;
  for (const std::string& name : header) {
    double ignored = 0.0;
    all_numbers = all_numbers && ParseNumber(name, &ignored) == NumberStatus::kOk;
  }
  if (all_numbers)
    throw InputError(file, header_line, 1,
                     "missing header row: the first line holds numbers; it must name the columns (e.g. t,x,y,z)");

  // names: non-empty, unique, at most one demo id column
  int demo_col = -1;
  std::vector<std::string> value_columns;
  std::map<std::string, int> index_of;
  for (int c = 0; c < columns; ++c) {
    const std::string& name = header[c];
    if (name.empty()) throw InputError(file, header_line, c + 1, "empty column name in the header");
    if (index_of.count(name))
      throw InputError(file, header_line, c + 1,
                       "duplicate column name '" + name + "' (also column " + std::to_string(index_of[name] + 1) + ")");
    index_of[name] = c;
    if (IsDemoColumn(name)) {
      if (demo_col >= 0)
        throw InputError(file, header_line, c + 1,
                         "two demo id columns ('" + header[demo_col] + "' and '" + name + "')");
      demo_col = c;
    } else {
      value_columns.push_back(name);
    }
  }
  const auto unknown = [&](const std::string& name, const char* role) {
    return InputError(file, header_line, 0,
                      std::string("unknown ") + role + " column '" + name + "' (columns: " + JoinNames(header) + ")");
  };

  // the input column and the channels, as column indices
  if (value_columns.empty()) throw InputError(file, header_line, 0, "no columns besides the demo id");
  const std::string input_name = options.input_column.empty() ? value_columns.front() : options.input_column;
  if (!index_of.count(input_name)) throw unknown(input_name, "input");
  const int input_col = index_of[input_name];
  if (input_col == demo_col)
    throw InputError(file, header_line, input_col + 1, "the demo id column cannot be the input column");
  std::vector<int> channel_cols;
  std::vector<std::string> channel_names;
  HST_ASSERT(!(options.input_only && !options.channels.empty()) && "input_only reads no channels");
  if (options.input_only) {
    // the input column alone
  } else if (options.channels.empty()) {
    for (int c = 0; c < columns; ++c)
      if (c != demo_col && c != input_col) channel_cols.push_back(c);
  } else {
    for (const std::string& name : options.channels) {
      if (!index_of.count(name)) throw unknown(name, "feature");
      const int c = index_of[name];
      if (c == input_col) continue;
      if (c == demo_col)
        throw InputError(file, header_line, c + 1, "the demo id column '" + name + "' cannot be a feature");
      if (std::find(channel_cols.begin(), channel_cols.end(), c) != channel_cols.end())
        throw InputError(file, header_line, c + 1, "feature '" + name + "' is selected twice");
      channel_cols.push_back(c);
    }
  }
  if (channel_cols.empty() && !options.input_only)
    throw InputError(file, header_line, 0, "no channels to read: the file has only the input column '" + input_name + "'");
  for (const int c : channel_cols) channel_names.push_back(header[c]);

  ParsedFile parsed;
  parsed.value_columns = value_columns;
  parsed.set.input_name = input_name;
  parsed.set.channels = channel_names;
  const int C = static_cast<int>(channel_cols.size());

  // rows, one demo at a time: samples collect in row-major buffers, copied into Eigen at the end
  std::vector<double> inputs;
  std::vector<double> values;
  std::map<std::string, long> seen_labels;  // label -> first line
  std::string label;
  long demo_first_line = 0;
  const auto finish_demo = [&] {
    if (demo_first_line == 0) return;
    const int T = static_cast<int>(inputs.size());
    if (T < options.min_samples)
      throw InputError(file, demo_first_line, 0,
                       (demo_col >= 0 ? "demo '" + label + "' has " : std::string("the file has ")) + std::to_string(T) +
                           (T == 1 ? " sample" : " samples") + "; at least " + std::to_string(options.min_samples) +
                           " are needed");
    Demonstration d;
    d.input = Eigen::Map<const Eigen::VectorXd>(inputs.data(), T);
    d.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(), T, C);
    parsed.set.demos.push_back(std::move(d));
    parsed.sources.push_back({demo_col >= 0 ? (stem.empty() ? label : stem + "/" + label) : stem, file, demo_first_line});
    inputs.clear();
    values.clear();
  };

  while (lines.Next(&line)) {
    if (IsSkippable(line)) continue;
    const long ln = lines.line_number();
    SplitFields(line, file, ln, options.max_columns, &fields);
    const int n = static_cast<int>(fields.size());
    if (n != columns)
      throw InputError(file, ln, (n < columns ? n : columns) + 1,
                       "ragged row: " + std::to_string(n) + (n == 1 ? " field" : " fields") + " where the header has " +
                           std::to_string(columns));

    // a new demo starts when the id changes; ids may not come back later
    if (demo_col >= 0) {
      const std::string& id = fields[demo_col];
      if (id.empty()) throw InputError(file, ln, demo_col + 1, "empty demo id");
      if (demo_first_line == 0 || id != label) {
        if (seen_labels.count(id))
          throw InputError(file, ln, demo_col + 1,
                           "demo '" + id + "' continues here after other demos (it started at line " +
                               std::to_string(seen_labels[id]) + "); the rows of one demo must be contiguous");
        finish_demo();
        label = id;
        demo_first_line = ln;
        seen_labels[id] = ln;
      }
    } else if (demo_first_line == 0) {
      demo_first_line = ln;
    }

    // the chosen cells as numbers
    const auto number = [&](int c) {
      double v = 0.0;
      switch (ParseNumber(fields[c], &v)) {
        case NumberStatus::kOk: return v;
        case NumberStatus::kEmpty:
          throw InputError(file, ln, c + 1, "column '" + header[c] + "': empty cell where a number is needed");
        case NumberStatus::kNotFinite:
          throw InputError(file, ln, c + 1, "column '" + header[c] + "': " + Shown(fields[c]) + " is not a finite number");
        case NumberStatus::kOutOfRange:
          throw InputError(file, ln, c + 1,
                           "column '" + header[c] + "': " + Shown(fields[c]) + " is out of the range of a double");
        case NumberStatus::kNotNumber: break;
      }
      throw InputError(file, ln, c + 1,
                       "column '" + header[c] + "': not a number: " + Shown(fields[c]) +
                           (options.channels.empty() ? " (choose the columns to read with --features)" : ""));
    };
    const double t = number(input_col);
    if (!inputs.empty() && !(t > inputs.back()))
      throw InputError(file, ln, input_col + 1,
                       "column '" + input_name + "' does not increase: " + FormatNumber(t) + " after " +
                           FormatNumber(inputs.back()) + " (the input must increase strictly within a demo)");
    inputs.push_back(t);
    for (const int c : channel_cols) values.push_back(number(c));
  }
  if (demo_first_line == 0) throw InputError(file, header_line, 0, "no data rows after the header");
  finish_demo();
  return parsed;
}

// the header fields of CSV text (after a BOM, blank lines and comments)
std::vector<std::string> HeaderOf(std::string_view text, const std::string& file) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  LineReader lines(text, file, CsvReadOptions{}.max_line_bytes);
  std::string_view line;
  std::vector<std::string> fields;
  while (lines.Next(&line)) {
    if (IsSkippable(line)) continue;
    SplitFields(line, file, lines.line_number(), CsvReadOptions{}.max_columns, &fields);
    return fields;
  }
  return {};
}

bool EndsWithCsv(const std::string& name) {
  return name.size() > 4 && Lower(name.substr(name.size() - 4)) == ".csv";
}

}  // namespace

//---------------- reading ----------------

DemoSet ParseDemoSetCsv(std::string_view text, const std::string& file_name, const CsvReadOptions& options,
                        std::vector<DemoSource>* sources) {
  ParsedFile parsed = ParseFile(text, file_name, options, fs::path(file_name).stem().string());
  if (sources) *sources = std::move(parsed.sources);
  return std::move(parsed.set);
}

DemoSet ReadDemoSet(const std::string& path, const CsvReadOptions& options, std::vector<DemoSource>* sources) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    const std::string text = ReadFileLimited(path, options.max_file_bytes);
    return ParseDemoSetCsv(text, path, options, sources);
  }

  // a folder: every visible *.csv in byte order of the names
  std::vector<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(path, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name.front() == '.' || !EndsWithCsv(name)) continue;
    if (entry.is_regular_file(ec) || entry.is_symlink(ec)) files.push_back(entry.path().string());
  }
  if (ec) throw InputError(path, 0, 0, "cannot list the folder: " + ec.message());
  if (files.empty()) throw InputError(path, 0, 0, "the folder holds no .csv files");
  std::sort(files.begin(), files.end());

  DemoSet set;
  std::vector<DemoSource> all_sources;
  std::vector<std::string> first_columns;
  CsvReadOptions each = options;
  std::size_t total_bytes = 0;
  for (std::size_t f = 0; f < files.size(); ++f) {
    const std::string text = ReadFileLimited(files[f], options.max_file_bytes);
    total_bytes += text.size();
    if (total_bytes > options.max_file_bytes)
      throw InputError(files[f], 0, 0,
                       "the folder's files together exceed the limit of " + std::to_string(options.max_file_bytes) + " bytes");
    // every file after the first must have the first one's columns (in any order)
    if (f > 0) {
      std::vector<std::string> columns;
      for (const std::string& name : HeaderOf(text, files[f]))
        if (!IsDemoColumn(name)) columns.push_back(name);
      std::vector<std::string> a = first_columns, b = columns;
      std::sort(a.begin(), a.end());
      std::sort(b.begin(), b.end());
      if (a != b)
        throw InputError(files[f], 1, 0,
                         "columns (" + JoinNames(columns) + ") differ from those of " + files[0] + " (" +
                             JoinNames(first_columns) + ")");
    }
    ParsedFile parsed = ParseFile(text, files[f], each, fs::path(files[f]).stem().string());
    if (f == 0) {
      // the first file fixes the input and channels of every other file
      set.input_name = parsed.set.input_name;
      set.channels = parsed.set.channels;
      first_columns = parsed.value_columns;
      each.input_column = set.input_name;
      each.channels = set.channels;
    }
    for (Demonstration& d : parsed.set.demos) set.demos.push_back(std::move(d));
    for (DemoSource& s : parsed.sources) all_sources.push_back(std::move(s));
  }
  if (sources) *sources = std::move(all_sources);
  return set;
}

std::vector<std::string> ReadCsvHeader(const std::string& path) {
  const std::string text = ReadFileLimited(path, CsvReadOptions{}.max_file_bytes);
  std::vector<std::string> header = HeaderOf(text, path);
  if (header.empty()) throw InputError(path, 0, 0, "empty file: expected a header row naming the columns (e.g. t,x,y,z)");
  return header;
}

//---------------- writing ----------------

std::string FormatNumber(double value, int decimals) {
  // fixed notation of 1e308 needs 309 digits before the point
  char buffer[400];
  decimals = std::min(decimals, 30);
  const std::to_chars_result r =
      decimals < 0 ? std::to_chars(buffer, buffer + sizeof buffer, value)
                   : std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::fixed, decimals);
  HST_ASSERT(r.ec == std::errc() && "the buffer holds any double");
  std::string s(buffer, r.ptr);
  // "-0.000" reads as zero; write it as zero
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

namespace {

// a column name as a header field that reads back as the same name: quoted ("" for a quote)
// when it holds a comma or a quote, starts or ends with a blank, starts a comment or is empty,
// which the reader would split, reject, trim or skip
std::string HeaderField(const std::string& name) {
  const bool plain = !name.empty() && !IsBlank(name.front()) && !IsBlank(name.back()) && name.front() != '#' &&
                     name.find_first_of(",\"") == std::string::npos;
  if (plain) return name;
  std::string quoted = "\"";
  for (const char c : name) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// the header line and then one demo's rows at a time, so large sets never sit in memory twice
template <typename Sink>
void EmitDemoSetCsv(const DemoSet& set, const CsvWriteOptions& options, Sink&& sink) {
  std::string out;
  if (options.demo_column) out += "demo,";
  out += HeaderField(set.input_name);
  for (const std::string& c : set.channels) out += "," + HeaderField(c);
  out += "\n";
  for (int m = 0; m < set.demo_count(); ++m) {
    const Demonstration& d = set.demos[m];
    HST_ASSERT(d.values.cols() == set.channel_count() && d.values.rows() == d.samples() &&
               "demonstration shape must match the set's channels");
    const std::string id = std::to_string(m + 1) + ",";
    for (int i = 0; i < d.samples(); ++i) {
      if (options.demo_column) out += id;
      out += FormatNumber(d.input(i), options.decimals);
      for (int c = 0; c < set.channel_count(); ++c) {
        out += ',';
        out += FormatNumber(d.values(i, c), options.decimals);
      }
      out += '\n';
    }
    sink(out);
    out.clear();
  }
  if (!out.empty()) sink(out);
}

}  // namespace

std::string FormatDemoSetCsv(const DemoSet& set, const CsvWriteOptions& options) {
  std::string text;
  EmitDemoSetCsv(set, options, [&](const std::string& piece) { text += piece; });
  return text;
}

void WriteDemoSetCsv(const std::string& path, const DemoSet& set, const CsvWriteOptions& options) {
  AtomicFileWriter writer(path);
  EmitDemoSetCsv(set, options, [&](const std::string& piece) { writer.Write(piece); });
  writer.Commit();
}

void WriteDemoSetFolder(const std::string& folder, const DemoSet& set, CsvWriteOptions options) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw InputError(folder, 0, 0, "cannot create the folder: " + ec.message());
  options.demo_column = false;
  const int digits = std::max(2, static_cast<int>(std::to_string(set.demo_count()).size()));
  for (int m = 0; m < set.demo_count(); ++m) {
    DemoSet one;
    one.input_name = set.input_name;
    one.channels = set.channels;
    one.demos = {set.demos[m]};
    std::string number = std::to_string(m + 1);
    number.insert(0, static_cast<std::size_t>(digits) - number.size(), '0');
    WriteDemoSetCsv((fs::path(folder) / ("demo_" + number + ".csv")).string(), one, options);
  }
}

void WriteCsvTable(const std::string& path, const std::vector<std::string>& names, const Eigen::MatrixXd& rows,
                   int decimals) {
  HST_ASSERT(static_cast<Eigen::Index>(names.size()) == rows.cols() && "one name per column");
  std::string out;
  for (std::size_t c = 0; c < names.size(); ++c) out += (c ? "," : "") + HeaderField(names[c]);
  out += '\n';
  for (Eigen::Index i = 0; i < rows.rows(); ++i) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      if (c) out += ',';
      out += FormatNumber(rows(i, c), decimals);
    }
    out += '\n';
  }
  WriteFileAtomic(path, out);
}

}  // namespace hst::core
