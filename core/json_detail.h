// PRIVATE to hst_core's .cpp files: reading JSON documents with errors that name the file and the
// JSON path of the bad value (e.g. "model.json: covariances[2][0][1]: not a finite number").
// Public core headers never include this (nlohmann-json stays a private dependency).
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace hst::core::detail {

using Json = nlohmann::json;

// reads typed values out of a parsed document; every failure is an InputError naming file + path
struct JsonReader {
  std::string file;  // shown in every message

  // parse text; a syntax error names the line and column
  Json Parse(std::string_view text) const;

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const;

  const Json& Object(const Json& v, const std::string& path) const;
  const Json& Array(const Json& v, const std::string& path) const;
  // a member of an object, or a failure naming the missing key
  const Json& Member(const Json& object, const char* key, const std::string& path) const;
  const Json* Optional(const Json& object, const char* key) const;
  // keys outside `known` are an error (for formats this project owns, where a typo must not pass)
  void OnlyKeys(const Json& object, const std::vector<std::string>& known, const std::string& path) const;

  double Number(const Json& v, const std::string& path) const;  // finite
  long Integer(const Json& v, const std::string& path, long min, long max) const;
  bool Boolean(const Json& v, const std::string& path) const;
  std::string String(const Json& v, const std::string& path) const;
  std::vector<std::string> Strings(const Json& v, const std::string& path) const;
  // a vector of n numbers (n < 0: any length up to max_size)
  Eigen::VectorXd Vector(const Json& v, const std::string& path, long n, long max_size = 1 << 20) const;
  // rows x cols numbers as nested arrays (rows < 0: any number of rows up to max_rows)
  Eigen::MatrixXd Matrix(const Json& v, const std::string& path, long rows, long cols, long max_rows = 1 << 20) const;
};

// "path[i]" and "path.key", with an empty path giving just the key
std::string At(const std::string& path, long index);
std::string At(const std::string& path, const char* key);

// JSON arrays of Eigen values (doubles keep full precision: they read back bit-identical)
Json ToJson(const Eigen::VectorXd& v);
Json ToJson(const Eigen::MatrixXd& m);  // rows as arrays

}  // namespace hst::core::detail
