#include "common/json_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace declutter {

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path + ": cannot open file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw BadInput(path + ": read error");
  return ss.str();
}

void WriteTextFile(const std::string& path, const std::string& text) {
  // Written to a temporary file, flushed and closed with every error checked, then renamed over
  // `path`: a failure (disk full) leaves the previous version of `path` intact and no partial file.
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw OutputError(path + ": cannot open " + tmp + " for writing (" + std::strerror(errno) + ")");
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0;
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!written || !closed) {
    const std::string why = std::strerror(written ? errno : write_errno);
    std::remove(tmp.c_str());
    throw OutputError(path + ": write error (" + why + ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot rename " + tmp + " (" + why + ")");
  }
}

nlohmann::json ParseJson(const std::string& text, const std::string& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // Translate the byte offset into line:column.
    std::size_t line = 1, col = 1;
    for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    std::string what = e.what();
    const auto pos = what.find("syntax error");
    throw BadInput(source + ":" + std::to_string(line) + ":" + std::to_string(col) + ": malformed JSON: " +
                   (pos == std::string::npos ? what : what.substr(pos)));
  } catch (const nlohmann::json::exception& e) {
    // E.g. out_of_range 406, a number too large for a double ("1e999"): bad input too (found by
    // fuzz/scene: it escaped as an internal error).
    throw BadInput(source + ": malformed JSON: " + e.what());
  }
}

nlohmann::json LoadJsonFile(const std::string& path) { return ParseJson(ReadTextFile(path), path); }

JsonReader::JsonReader(const nlohmann::json& json, std::string source) : JsonReader(&json, std::move(source), "$") {}

JsonReader::JsonReader(const nlohmann::json* json, std::string source, std::string path)
    : json_(json), source_(std::move(source)), path_(std::move(path)) {}

std::string JsonReader::Where() const { return source_ + ": " + path_; }
std::string JsonReader::Where(const std::string& key) const { return source_ + ": " + path_ + "." + key; }

bool JsonReader::Has(const std::string& key) const {
  if (!json_->is_object()) Fail("expected a JSON object");
  known_.insert(key);
  return json_->contains(key);
}

const nlohmann::json& JsonReader::Field(const std::string& key) const { return json_->at(key); }

void JsonReader::Fail(const std::string& key, const std::string& message) const {
  throw BadInput(Where(key) + ": " + message);
}
void JsonReader::Fail(const std::string& message) const { throw BadInput(Where() + ": " + message); }

namespace {
std::string TypeName(const nlohmann::json& j) { return j.type_name(); }
}  // namespace

void JsonReader::Convert(const std::string& key, const nlohmann::json& j, double* out) const {
  if (!j.is_number()) Fail(key, "expected a number, got " + TypeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) Fail(key, "expected a finite number");
  *out = v;
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, int* out) const {
  if (!j.is_number_integer()) Fail(key, "expected an integer, got " + TypeName(j) + " " + j.dump());
  const auto v = j.get<std::int64_t>();
  if (v < INT32_MIN || v > INT32_MAX) Fail(key, "integer out of range: " + j.dump());
  *out = static_cast<int>(v);
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, std::int64_t* out) const {
  if (!j.is_number_integer()) Fail(key, "expected an integer, got " + TypeName(j) + " " + j.dump());
  *out = j.get<std::int64_t>();
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, std::uint64_t* out) const {
  if (!j.is_number_unsigned()) Fail(key, "expected a non-negative integer, got " + j.dump());
  *out = j.get<std::uint64_t>();
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, bool* out) const {
  if (!j.is_boolean()) Fail(key, "expected true or false, got " + TypeName(j));
  *out = j.get<bool>();
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, std::string* out) const {
  if (!j.is_string()) Fail(key, "expected a string, got " + TypeName(j));
  *out = j.get<std::string>();
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, std::vector<double>* out) const {
  if (!j.is_array()) Fail(key, "expected an array of numbers, got " + TypeName(j));
  out->clear();
  for (std::size_t i = 0; i < j.size(); ++i) {
    double v;
    Convert(key + "[" + std::to_string(i) + "]", j[i], &v);
    out->push_back(v);
  }
}

namespace {
template <int N>
void ConvertFixed(const JsonReader& r, const std::string& key, const nlohmann::json& j,
                  Eigen::Matrix<double, N, 1>* out) {
  if (!j.is_array() || j.size() != N)
    r.Fail(key, "expected an array of " + std::to_string(N) + " numbers, got " + j.dump());
  for (int i = 0; i < N; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
      r.Fail(key + "[" + std::to_string(i) + "]", "expected a finite number, got " + j[i].dump());
    (*out)(i) = j[i].get<double>();
  }
}
}  // namespace

void JsonReader::Convert(const std::string& key, const nlohmann::json& j, Eigen::Vector2d* out) const {
  ConvertFixed<2>(*this, key, j, out);
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, Eigen::Vector3d* out) const {
  ConvertFixed<3>(*this, key, j, out);
}
void JsonReader::Convert(const std::string& key, const nlohmann::json& j, Eigen::Vector4d* out) const {
  ConvertFixed<4>(*this, key, j, out);
}

JsonReader JsonReader::Child(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing required object");
  const nlohmann::json& j = Field(key);
  if (!j.is_object()) Fail(key, "expected a JSON object, got " + TypeName(j));
  return JsonReader(&j, source_, path_ + "." + key);
}

std::vector<JsonReader> JsonReader::Elements(const std::string& key) const {
  if (!Has(key)) Fail(key, "missing required array");
  const nlohmann::json& j = Field(key);
  if (!j.is_array()) Fail(key, "expected an array, got " + TypeName(j));
  std::vector<JsonReader> out;
  for (std::size_t i = 0; i < j.size(); ++i)
    out.push_back(JsonReader(&j[i], source_, path_ + "." + key + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<JsonReader> JsonReader::Elements() const {
  if (!json_->is_array()) Fail("expected an array, got " + TypeName(*json_));
  std::vector<JsonReader> out;
  for (std::size_t i = 0; i < json_->size(); ++i)
    out.push_back(JsonReader(&(*json_)[i], source_, path_ + "[" + std::to_string(i) + "]"));
  return out;
}

void JsonReader::RejectUnknownKeys() const {
  if (!json_->is_object()) return;
  for (auto it = json_->begin(); it != json_->end(); ++it) {
    if (!known_.count(it.key())) Fail(it.key(), "unknown field");
  }
}

void JsonReader::RequirePositive(const std::string& key, double value) const {
  if (!(value > 0)) Fail(key, "must be > 0 (got " + std::to_string(value) + ")");
}

void JsonReader::RequireRange(const std::string& key, double value, double lo, double hi) const {
  if (!(value >= lo && value <= hi))
    Fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + std::to_string(value) + ")");
}

}  // namespace declutter
