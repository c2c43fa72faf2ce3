#pragma once
// The walk over one config declared with common/config_fields.h (tests/common/config_fields_test.cc
// walks every config; tests/ros/ the ROS one): its defaults written and read back, then, field by
// field, an unknown key, a wrong type, an out-of-range value (each element of an array too), a name
// outside the choices, a zero vector where one is not allowed and a missing required key, each
// rejected with BadInput naming the file and the field's JSON path.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "common/config_fields.h"
#include "common/error.h"

namespace declutter::testing {
inline constexpr const char* kSource = "walk.json";

// The error of reading `j` as a T, or "" if it was accepted.
template <typename T>
std::string RejectionOf(const nlohmann::json& j) {
  try {
    ConfigFromJson<T>(j, kSource);
  } catch (const BadInput& e) {
    return e.what();
  }
  return "";
}

// True if `message` names `path` of walk.json as a whole (followed by ':' or '[', so that
// $.top_gap_m is not found in $.top_gap_min_pixels).
inline bool NamesPath(const std::string& message, const std::string& path) {
  const std::string where = std::string(kSource) + ": " + path;
  for (std::size_t at = message.find(where); at != std::string::npos; at = message.find(where, at + 1)) {
    const std::size_t end = at + where.size();
    if (end < message.size() && (message[end] == ':' || message[end] == '[')) return true;
  }
  return false;
}

// JSON values of other types than the field's (a number for a string, a string for a number, ...).
inline std::vector<nlohmann::json> WrongTypes(const ConfigFieldRow& row) {
  if (row.type == "integer") return {"7", 0.5, true};
  if (row.type == "number") return {"0.1", true, nlohmann::json::array()};
  if (row.type == "bool") return {1, "true"};
  if (row.type == "string") return {1, false};
  if (row.type == "object") return {1, "x", nlohmann::json::array()};
  if (row.type == "array of objects") return {1, "x", nlohmann::json::object()};
  return {"x", 1};  // fixed-size vectors and arrays of numbers
}

// Values just outside the field's valid numbers.
inline std::vector<nlohmann::json> OutOfRange(const ConfigFieldRow& row) {
  std::vector<nlohmann::json> out;
  if (row.type != "integer" && row.type != "number") return out;
  const FieldCheck& c = row.check;
  const auto add = [&](double v) {
    // The bounds of integers are integers; as a parser would give them (unsigned when >= 0).
    if (row.type == "integer" && v >= 0) out.push_back(static_cast<unsigned long long>(v));
    else if (row.type == "integer") out.push_back(static_cast<long long>(v));
    else out.push_back(v);
  };
  if (std::isfinite(c.lo)) add(c.lo_open ? c.lo : c.lo - 1);
  if (std::isfinite(c.hi)) add(c.hi_open ? c.hi : c.hi + 1);
  return out;
}

template <typename T>
void Walk(const std::string& name) {
  INFO("config " << name);
  const nlohmann::json defaults = ConfigToJson(T{});
  // Every field written; read back over the defaults, the same config.
  const T back = ConfigFromJson<T>(defaults, kSource);
  CHECK(ConfigToJson(back) == defaults);
  const std::vector<ConfigFieldRow> rows = ConfigFieldRows<T>();
  REQUIRE(!rows.empty());
  nlohmann::json unknown = defaults;
  unknown["no_such_field"] = 1;
  CHECK(NamesPath(RejectionOf<T>(unknown), "$.no_such_field"));
  int leaves = 0, ranged = 0;
  for (const ConfigFieldRow& row : rows) {
    INFO("field " << row.key << " at " << row.json_path);
    CHECK(!row.doc.empty());
    if (row.json_pointer.empty()) continue;  // an element of an array that is empty by default
    const nlohmann::json::json_pointer at(row.json_pointer);
    REQUIRE(defaults.contains(at));
    CHECK(defaults.at(at) == row.value);
    for (const nlohmann::json& wrong : WrongTypes(row)) {
      nlohmann::json j = defaults;
      j[at] = wrong;
      INFO("wrong type " << wrong.dump());
      CHECK(NamesPath(RejectionOf<T>(j), row.json_path));
    }
    if (row.is_object) {
      if (row.value.is_object()) {
        nlohmann::json j = defaults;
        j[at]["no_such_field"] = 1;
        CHECK(NamesPath(RejectionOf<T>(j), row.json_path + ".no_such_field"));
      }
      continue;
    }
    ++leaves;
    for (const nlohmann::json& v : OutOfRange(row)) {
      nlohmann::json j = defaults;
      j[at] = v;
      INFO("out of range " << v.dump() << " (valid: " << row.valid << ")");
      const std::string why = RejectionOf<T>(j);
      CHECK(NamesPath(why, row.json_path));
      CHECK(why.find("must be") != std::string::npos);
      ++ranged;
    }
    if (row.value.is_array() && !row.value.empty() && row.check.bounded()) {  // each element is checked
      const double bad = std::isfinite(row.check.lo) ? row.check.lo - 1 : row.check.hi + 1;
      nlohmann::json j = defaults;
      j[at][row.value.size() - 1] = bad;
      CHECK(NamesPath(RejectionOf<T>(j), row.json_path + "[" + std::to_string(row.value.size() - 1) + "]"));
      ++ranged;
    }
    if (!row.choices.empty()) {
      nlohmann::json j = defaults;
      j[at] = "no-such-choice";
      CHECK(NamesPath(RejectionOf<T>(j), row.json_path));
      for (const std::string& choice : row.choices) {  // each name reads back as itself
        nlohmann::json k = defaults;
        k[at] = choice;
        CHECK(RejectionOf<T>(k).empty());
        CHECK(ConfigToJson(ConfigFromJson<T>(k, kSource)).at(at) == choice);
      }
    }
    if (row.check.non_zero) {
      nlohmann::json j = defaults;
      j[at] = nlohmann::json::array();
      for (std::size_t i = 0; i < row.value.size(); ++i) j[at].push_back(0.0);
      CHECK(NamesPath(RejectionOf<T>(j), row.json_path));
    }
    if (row.check.required) {
      nlohmann::json j = defaults;
      j[at.parent_pointer()].erase(at.back());
      CHECK(NamesPath(RejectionOf<T>(j), row.json_path));
    }
  }
  CHECK(leaves > 0);
  INFO(name << ": " << leaves << " fields, " << ranged << " out-of-range cases");
  SUCCEED();
}


}  // namespace declutter::testing
