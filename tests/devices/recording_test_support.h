// Reading recorder output in tests: the header and the numeric rows of a recording CSV, strictly
// (any malformed row fails the read), plus temporary folders.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hst::dev::testing {

struct RecordingFile {
  bool ok = false;                         // every line parsed
  std::string error;                       // why not
  std::string header;
  std::vector<std::vector<double>> rows;   // 11 numbers per row
  double last_t() const { return rows.empty() ? -1.0 : rows.back()[0]; }
};

inline RecordingFile ReadRecording(const std::string& path) {
  RecordingFile file;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    file.error = "cannot open " + path;
    return file;
  }
  std::string line;
  if (!std::getline(in, file.header)) {
    file.error = "empty file";
    return file;
  }
  long number = 1;
  while (std::getline(in, line)) {
    ++number;
    std::vector<double> row;
    std::stringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) {
      char* end = nullptr;
      const double v = std::strtod(field.c_str(), &end);
      if (field.empty() || end != field.c_str() + field.size()) {
        file.error = "line " + std::to_string(number) + ": not a number: '" + field + "'";
        return file;
      }
      row.push_back(v);
    }
    if (row.size() != 11) {
      file.error = "line " + std::to_string(number) + ": " + std::to_string(row.size()) + " fields";
      return file;
    }
    file.rows.push_back(std::move(row));
  }
  if (in.bad()) {
    file.error = "read error";
    return file;
  }
  file.ok = true;
  return file;
}

// a fresh empty folder under the system's temporary folder, removed by the destructor
class TempFolder {
 public:
  explicit TempFolder(const std::string& name) {
    path_ = std::filesystem::temp_directory_path() / ("hst_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string operator/(const std::string& file) const { return (path_ / file).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace hst::dev::testing
