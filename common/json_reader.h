#pragma once
/// @file
/// Strict, path-tracking reading of JSON documents (scenes, configs, records).
///
/// Every config and scene loader reads through a `JsonReader`, so that a bad field is reported with
/// its full location, e.g. `scenes/a.json: $.objects[2].size[0]: must be > 0 (got -0.1)`, unknown keys
/// are rejected, and types are checked. All failures throw `declutter::BadInput`.
///
///     JsonReader r(json, "config.json");
///     r.Optional("push_step_m", &cfg.push_step_m);
///     r.RejectUnknownKeys();

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

#include "common/error.h"

namespace declutter {

/// Reads a whole file; throws BadInput naming the file if it cannot be read.
std::string ReadTextFile(const std::string& path);
/// Writes a whole file atomically (temp file + rename); throws Error on failure.
void WriteTextFile(const std::string& path, const std::string& text);
/// Parses a JSON file; throws BadInput with the file name, line and column on malformed JSON.
nlohmann::json LoadJsonFile(const std::string& path);
/// Parses JSON text; `source` names the text in error messages.
nlohmann::json ParseJson(const std::string& text, const std::string& source);

/// A view of one JSON object (or value) with its location, for strict field-by-field reading.
class JsonReader {
 public:
  /// `source` names the document (usually its file name); the object itself is at `$`.
  JsonReader(const nlohmann::json& json, std::string source);

  /// Location of this value, e.g. `a.json: $.objects[2]`.
  std::string Where() const;
  /// Location of field `key` of this object.
  std::string Where(const std::string& key) const;
  /// True if this object has field `key` (and marks it as known).
  bool Has(const std::string& key) const;
  /// The raw JSON of this value.
  const nlohmann::json& json() const { return *json_; }

  /// Reads `key` into `*out` if present; leaves `*out` (the default) otherwise. Type-checked.
  template <typename T>
  void Optional(const std::string& key, T* out) const;
  /// Reads `key` into `*out`; throws BadInput if it is missing.
  template <typename T>
  void Required(const std::string& key, T* out) const;

  /// The object at field `key` (must be a JSON object).
  JsonReader Child(const std::string& key) const;
  /// The elements of the array at field `key` (must be an array).
  std::vector<JsonReader> Elements(const std::string& key) const;
  /// The elements of this value, which must be an array.
  std::vector<JsonReader> Elements() const;

  /// Throws BadInput naming the first field of this object that no Optional/Required/Has/Child/
  /// Elements call asked for (catches typos such as "sise").
  void RejectUnknownKeys() const;
  /// Throws BadInput "`Where(key)`: `message`".
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  /// Throws BadInput "`Where()`: `message`".
  [[noreturn]] void Fail(const std::string& message) const;

  /// Demands `value > 0` for field `key` (already read), naming it otherwise.
  void RequirePositive(const std::string& key, double value) const;
  /// Demands `lo <= value <= hi` for field `key` (already read).
  void RequireRange(const std::string& key, double value, double lo, double hi) const;

 private:
  JsonReader(const nlohmann::json* json, std::string source, std::string path);
  const nlohmann::json& Field(const std::string& key) const;
  void Convert(const std::string& key, const nlohmann::json& j, double* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, int* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, std::int64_t* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, std::uint64_t* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, bool* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, std::string* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, std::vector<double>* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, Eigen::Vector2d* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, Eigen::Vector3d* out) const;
  void Convert(const std::string& key, const nlohmann::json& j, Eigen::Vector4d* out) const;

  const nlohmann::json* json_;
  std::string source_;
  std::string path_;
  mutable std::set<std::string> known_;
};

template <typename T>
void JsonReader::Optional(const std::string& key, T* out) const {
  if (!Has(key)) return;
  Convert(key, Field(key), out);
}

template <typename T>
void JsonReader::Required(const std::string& key, T* out) const {
  if (!Has(key)) Fail(key, "missing required field");
  Convert(key, Field(key), out);
}

/// JSON array of a fixed-size Eigen vector (for writing records and configs).
template <typename Derived>
nlohmann::json ToJson(const Eigen::MatrixBase<Derived>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

}  // namespace declutter
