#include "core/json_detail.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hst::core::detail {

namespace {

const char* TypeName(const Json& v) {
  switch (v.type()) {
    case Json::value_t::null: return "null";
    case Json::value_t::object: return "an object";
    case Json::value_t::array: return "an array";
    case Json::value_t::string: return "a string";
    case Json::value_t::boolean: return "a boolean";
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float: return "a number";
    default: return "an unknown value";
  }
}

}  // namespace

std::string At(const std::string& path, long index) { return path + "[" + std::to_string(index) + "]"; }
std::string At(const std::string& path, const char* key) { return path.empty() ? std::string(key) : path + "." + key; }

Json JsonReader::Parse(std::string_view text) const {
  // our documents nest a few levels; refuse absurd nesting before building a tree of it
  constexpr int kMaxDepth = 64;
  int depth = 0;
  bool in_string = false;
  long line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxDepth) throw InputError(file, line, 0, "JSON nested deeper than 64 levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  // turn a byte offset into a line and column a person can find
  const auto fail_at = [&](std::size_t byte, const std::string& what) {
    byte = std::min(byte, text.size());
    long line = 1, column = 1;
    for (std::size_t i = 0; i < byte; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw InputError(file, line, column, what);
  };
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    // nlohmann prefixes "[json.exception.parse_error.101] parse error at line 1, column 2: "
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos) what = what.substr(colon + 2);
    fail_at(e.byte == 0 ? 0 : e.byte - 1, "not valid JSON: " + what);
  } catch (const Json::out_of_range& e) {
    // a number too large for a double ("number overflow parsing '1e999'"): no offset is given,
    // so point at the first occurrence of the number itself
    const std::string what = e.what();
    const std::size_t open = what.find('\'');
    const std::size_t close = what.rfind('\'');
    std::size_t byte = 0;
    if (open != std::string::npos && close > open) {
      const std::size_t at = text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string_view::npos) byte = at;
    }
    fail_at(byte, "a number is too large" +
                      (open != std::string::npos && close > open ? ": " + what.substr(open, close - open + 1) : std::string()));
  }
  return {};  // not reached: fail_at throws
}

void JsonReader::Fail(const std::string& path, const std::string& what) const {
  throw InputError(file, 0, 0, path.empty() ? what : path + ": " + what);
}

const Json& JsonReader::Object(const Json& v, const std::string& path) const {
  if (!v.is_object()) Fail(path, std::string("expected an object, found ") + TypeName(v));
  return v;
}

const Json& JsonReader::Array(const Json& v, const std::string& path) const {
  if (!v.is_array()) Fail(path, std::string("expected an array, found ") + TypeName(v));
  return v;
}

const Json& JsonReader::Member(const Json& object, const char* key, const std::string& path) const {
  Object(object, path);
  const auto it = object.find(key);
  if (it == object.end()) Fail(path, std::string("missing key '") + key + "'");
  return *it;
}

const Json* JsonReader::Optional(const Json& object, const char* key) const {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

void JsonReader::OnlyKeys(const Json& object, const std::vector<std::string>& known, const std::string& path) const {
  for (auto it = object.begin(); it != object.end(); ++it) {
    if (std::find(known.begin(), known.end(), it.key()) != known.end()) continue;
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    Fail(path, "unknown key '" + it.key() + "' (known keys: " + list + ")");
  }
}

double JsonReader::Number(const Json& v, const std::string& path) const {
  if (!v.is_number()) {
    // nlohmann writes NaN and infinity as null
    Fail(path, v.is_null() ? "expected a finite number, found null (NaN or infinity when written)"
                           : std::string("expected a number, found ") + TypeName(v));
  }
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail(path, "not a finite number");
  return d;
}

long JsonReader::Integer(const Json& v, const std::string& path, long min, long max) const {
  const double d = Number(v, path);
  if (d != std::floor(d)) Fail(path, "expected a whole number, found " + v.dump());
  if (d < static_cast<double>(min) || d > static_cast<double>(max))
    Fail(path, v.dump() + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<long>(d);
}

bool JsonReader::Boolean(const Json& v, const std::string& path) const {
  if (!v.is_boolean()) Fail(path, std::string("expected true or false, found ") + TypeName(v));
  return v.get<bool>();
}

std::string JsonReader::String(const Json& v, const std::string& path) const {
  if (!v.is_string()) Fail(path, std::string("expected a string, found ") + TypeName(v));
  return v.get<std::string>();
}

std::vector<std::string> JsonReader::Strings(const Json& v, const std::string& path) const {
  Array(v, path);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(String(v[i], At(path, static_cast<long>(i))));
  return out;
}

Eigen::VectorXd JsonReader::Vector(const Json& v, const std::string& path, long n, long max_size) const {
  Array(v, path);
  const long size = static_cast<long>(v.size());
  if (n >= 0 && size != n)
    Fail(path, "expected " + std::to_string(n) + (n == 1 ? " number" : " numbers") + ", found " + std::to_string(size));
  if (size > max_size) Fail(path, std::to_string(size) + " numbers exceed the limit of " + std::to_string(max_size));
  Eigen::VectorXd out(size);
  for (long i = 0; i < size; ++i) out(i) = Number(v[static_cast<std::size_t>(i)], At(path, i));
  return out;
}

Eigen::MatrixXd JsonReader::Matrix(const Json& v, const std::string& path, long rows, long cols, long max_rows) const {
  Array(v, path);
  const long r = static_cast<long>(v.size());
  if (rows >= 0 && r != rows)
    Fail(path, "expected " + std::to_string(rows) + (rows == 1 ? " row" : " rows") + ", found " + std::to_string(r));
  if (r > max_rows) Fail(path, std::to_string(r) + " rows exceed the limit of " + std::to_string(max_rows));
  Eigen::MatrixXd out(r, cols);
  for (long i = 0; i < r; ++i) out.row(i) = Vector(v[static_cast<std::size_t>(i)], At(path, i), cols).transpose();
  return out;
}

Json ToJson(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

Json ToJson(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) a.push_back(ToJson(Eigen::VectorXd(m.row(i).transpose())));
  return a;
}

}  // namespace hst::core::detail
