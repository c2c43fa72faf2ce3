#pragma once
/// @file
/// Config fields declared once. A config struct lists each field in one X-macro line (type, name,
/// default, valid values, one-line doc), as MuJoCo lists mjModel's fields in mjxmacro.h:
///
///     #define DECLUTTER_IK_CONFIG_FIELDS(FIELD)  (each line but the last ends in a backslash)
///       FIELD(double, position_tolerance_m, 1e-5, Positive(), "largest accepted TCP position error")
///       FIELD(int, max_iterations, 60, InRange(1, 100000), "iterations per attempt")
///     struct IkConfig {
///       DECLUTTER_CONFIG_FIELDS(DECLUTTER_IK_CONFIG_FIELDS)
///     };
///
/// DECLUTTER_CONFIG_FIELDS declares the members with their defaults and a `VisitFields` that hands
/// each field (its FieldInfo and a reference to it) to a visitor. Everything else is derived from it
/// by the functions below, one spelling for every config:
///
/// - `ReadConfig(reader, &config)` / `ConfigFromJson<T>(json, source)` / `LoadConfigFile<T>(path)`:
///   the fields present overwrite the config's values, unknown keys and wrong types are rejected,
///   then `ValidateConfig` runs; every error names the file and the JSON path
///   (`run.json: $.segmentation.voxel_resolution_m: must be > 0 (got -0.1)`);
/// - `ConfigToJson(config)`: every field, as ReadConfig reads it (the records' effective config);
/// - `ValidateConfig(config, source)`: each field's valid values, then the struct's own checks
///   between fields (an optional `static void CheckRelations(const T&, const ConfigPath&)`);
/// - `ConfigFieldRows(defaults)` / `ConfigHelpText(rows)`: the field table of `declutter config`.
///
/// Field types: bool, int, std::int64_t, std::uint64_t (std::size_t), double, std::string,
/// std::vector<std::string>, std::vector<double>, std::array<double, N> (exactly N numbers), Eigen::Vector2d/3d/4d, an enum
/// (read and written as its names: a free function `const EnumNames<E>& ConfigEnumNames(E)` found by
/// argument-dependent lookup), another config (a JSON object) and a std::vector of configs (a JSON
/// array of objects). The unit is the name's suffix (`_m`, `_rad`, `_s`, `_m_per_s`, ...: FieldUnit).
/// Every config also accepts a "_comment" key. The checks (Positive(), InRange(lo, hi), OneOf(...),
/// ...) live in namespace field_checks, which the declarations see unqualified.
///
/// A default that contains a comma goes in parentheses (`(std::vector<Rung>{{1, 2}, {3, 4}})`).
/// Comments inside the list are block comments (a line comment would swallow the continuation).

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"

namespace declutter {

/// The valid values of one field: an interval (numbers, and each element of a vector), a list of
/// choices (strings), non-zero (vectors); `required`: the key must be present (array elements).
struct FieldCheck {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;   ///< lo itself is invalid
  bool hi_open = false;   ///< hi itself is invalid
  bool non_zero = false;  ///< a vector must not be (nearly) zero
  bool required = false;  ///< the key must be present when read
  std::array<const char*, 12> choices{};  ///< valid strings (num_choices of them)
  int num_choices = 0;

  /// The same check with the key required.
  FieldCheck Required() const {
    FieldCheck c = *this;
    c.required = true;
    return c;
  }
  /// True if some number is out of range (lo or hi is finite).
  bool bounded() const { return std::isfinite(lo) || std::isfinite(hi); }
  /// "> 0", "in [0, 1)", "one of a | b", "non-zero", "" (anything).
  std::string Describe() const;
  /// Empty if `v` is valid, else why not ("must be > 0 (got -0.1)").
  std::string Violation(double v) const;
  /// Empty if `s` is one of the choices (or there are none), else why not.
  std::string Violation(const std::string& s) const;
};

/// The checks a field declaration names (in their own namespace: the declarations see them
/// unqualified, nothing else does).
namespace field_checks {

/// Any value of the field's type.
inline FieldCheck Any() { return {}; }
/// v > 0.
inline FieldCheck Positive() {
  FieldCheck c;
  c.lo = 0;
  c.lo_open = true;
  return c;
}
/// v >= 0.
inline FieldCheck NonNegative() {
  FieldCheck c;
  c.lo = 0;
  return c;
}
/// v >= lo.
inline FieldCheck AtLeast(double lo) {
  FieldCheck c;
  c.lo = lo;
  return c;
}
/// lo <= v <= hi.
inline FieldCheck InRange(double lo, double hi) {
  FieldCheck c;
  c.lo = lo;
  c.hi = hi;
  return c;
}
/// lo < v <= hi.
inline FieldCheck InRangeAboveLow(double lo, double hi) {
  FieldCheck c = InRange(lo, hi);
  c.lo_open = true;
  return c;
}
/// lo <= v < hi.
inline FieldCheck InRangeBelowHigh(double lo, double hi) {
  FieldCheck c = InRange(lo, hi);
  c.hi_open = true;
  return c;
}
/// lo < v < hi.
inline FieldCheck InOpenRange(double lo, double hi) {
  FieldCheck c = InRange(lo, hi);
  c.lo_open = c.hi_open = true;
  return c;
}
/// A vector that is finite and not (nearly) zero.
inline FieldCheck NonZero() {
  FieldCheck c;
  c.non_zero = true;
  return c;
}
/// One of the given strings (at most 12).
template <typename... Names>
FieldCheck OneOf(Names... names) {
  static_assert(sizeof...(Names) >= 1 && sizeof...(Names) <= 12, "OneOf takes 1 to 12 names");
  FieldCheck c;
  c.choices = {{names...}};
  c.num_choices = static_cast<int>(sizeof...(Names));
  return c;
}

}  // namespace field_checks

/// What a config declares about one field.
struct FieldInfo {
  const char* key;   ///< the member's name, also its JSON key
  const char* doc;   ///< one line
  FieldCheck check;  ///< valid values
};

/// The unit a key's suffix names: "m" for `_m`, "rad/s" for `_rad_per_s`, "" for none.
std::string FieldUnit(const std::string& key);

/// The names of an enum's values, in declaration order (ConfigEnumNames returns one).
template <typename E>
using EnumNames = std::vector<std::pair<E, const char*>>;

/// Where a field is, built only when an error is reported: "run.json: $.segmentation.voxel_m".
class ConfigPath {
 public:
  /// `root` is the location of the config itself, e.g. "run.json: $" (must outlive the path).
  explicit ConfigPath(const std::string& root) : root_(&root) {}
  /// Field `key` of this object.
  ConfigPath Field(const char* key) const { return ConfigPath(this, key, -1); }
  /// Element `index` of this array.
  ConfigPath Index(std::size_t index) const { return ConfigPath(this, nullptr, static_cast<long>(index)); }
  /// The location as text.
  std::string Str() const;
  /// Throws BadInput "`Str()`: `message`".
  [[noreturn]] void Fail(const std::string& message) const;
  /// Throws BadInput naming field `key` of this object.
  [[noreturn]] void Fail(const char* key, const std::string& message) const { Field(key).Fail(message); }

 private:
  ConfigPath(const ConfigPath* parent, const char* key, long index) : parent_(parent), key_(key), index_(index) {}
  const std::string* root_ = nullptr;
  const ConfigPath* parent_ = nullptr;
  const char* key_ = nullptr;
  long index_ = -1;
};

/// Declares the fields of LIST (an X-macro taking FIELD(type, name, default, check, doc)) as members
/// with their defaults, and `VisitFields(self, visit)`, which calls visit(FieldInfo, self.name) for
/// each field in order (`self` a T or a const T).
#define DECLUTTER_CONFIG_FIELDS(LIST)                  \
  LIST(DECLUTTER_CONFIG_MEMBER_)                       \
  template <typename Self, typename Visit>             \
  static void VisitFields(Self& self, Visit&& visit) { \
    using namespace ::declutter::field_checks;         \
    LIST(DECLUTTER_CONFIG_VISIT_)                      \
  }
#define DECLUTTER_CONFIG_MEMBER_(type, name, value, check, doc) type name = value;
#define DECLUTTER_CONFIG_VISIT_(type, name, value, check, doc) visit(::declutter::FieldInfo{#name, doc, check}, self.name);

namespace config_internal {

struct NoVisit {
  template <typename V>
  void operator()(const FieldInfo&, V&) const {}
};

template <typename T, typename = void>
struct IsConfig : std::false_type {};
template <typename T>
struct IsConfig<T, std::void_t<decltype(T::VisitFields(std::declval<T&>(), NoVisit{}))>> : std::true_type {};

template <typename T>
struct IsConfigVector : std::false_type {};
template <typename T, typename A>
struct IsConfigVector<std::vector<T, A>> : IsConfig<T> {};

template <typename T, typename = void>
struct HasRelations : std::false_type {};
template <typename T>
struct HasRelations<T, std::void_t<decltype(T::CheckRelations(std::declval<const T&>(), std::declval<const ConfigPath&>()))>>
    : std::true_type {};

template <typename T>
struct IsEigenMatrix : std::false_type {};
template <typename S, int R, int C, int O, int MR, int MC>
struct IsEigenMatrix<Eigen::Matrix<S, R, C, O, MR, MC>> : std::true_type {};
template <typename T>
constexpr bool kIsEigen = IsEigenMatrix<T>::value;

template <typename T>
constexpr bool kIsStrings = std::is_same_v<T, std::vector<std::string>>;

template <typename T>
struct IsDoubleArray : std::false_type {};
template <std::size_t N>
struct IsDoubleArray<std::array<double, N>> : std::true_type {};

std::string Quoted(const std::string& s);
std::string Number(double v);

template <typename E>
const char* FindEnumName(E value) {
  for (const auto& [v, name] : ConfigEnumNames(E{}))
    if (v == value) return name;
  return nullptr;
}

template <typename E>
std::string EnumChoices() {
  std::string out;
  for (const auto& [v, name] : ConfigEnumNames(E{})) out += (out.empty() ? "" : ", ") + Quoted(name);
  return out;
}

}  // namespace config_internal

/// The name of an enum value as configs write it ("?" for a value without a name).
template <typename E>
const char* EnumName(E value) {
  const char* name = config_internal::FindEnumName(value);
  return name ? name : "?";
}

template <typename T>
void ReadConfig(const JsonReader& r, T* config);
template <typename T>
void ValidateConfigAt(const T& config, const ConfigPath& where);

namespace config_internal {

template <typename T>
void ReadFieldsOnly(const JsonReader& r, T* config);

template <typename V>
void ReadField(const JsonReader& r, const FieldInfo& f, V* value) {
  if (!r.Has(f.key)) {
    if (f.check.required) r.Fail(f.key, "missing required field");
    return;
  }
  if constexpr (IsConfig<V>::value) {
    ReadFieldsOnly(r.Child(f.key), value);
  } else if constexpr (IsConfigVector<V>::value) {
    value->clear();
    for (const JsonReader& e : r.Elements(f.key)) {
      typename V::value_type x{};
      ReadFieldsOnly(e, &x);
      value->push_back(std::move(x));
    }
  } else if constexpr (kIsStrings<V>) {
    std::vector<std::string> names;
    for (const JsonReader& e : r.Elements(f.key)) {
      if (!e.json().is_string()) e.Fail("expected a string, got " + e.json().dump());
      names.push_back(e.json().template get<std::string>());
    }
    *value = std::move(names);
  } else if constexpr (IsDoubleArray<V>::value) {
    std::vector<double> v;
    r.Optional(f.key, &v);
    if (v.size() != value->size())
      r.Fail(f.key, "expected " + std::to_string(value->size()) + " numbers, got " + std::to_string(v.size()));
    std::copy(v.begin(), v.end(), value->begin());
  } else if constexpr (std::is_enum_v<V>) {
    std::string s;
    r.Optional(f.key, &s);
    for (const auto& [v, name] : ConfigEnumNames(V{})) {
      if (s == name) {
        *value = v;
        return;
      }
    }
    r.Fail(f.key, "must be one of " + EnumChoices<V>() + " (got " + Quoted(s) + ")");
  } else {
    r.Optional(f.key, value);
  }
}

/// Reads the fields present (overwriting), rejects unknown keys; no validation.
template <typename T>
void ReadFieldsOnly(const JsonReader& r, T* config) {
  if (!r.json().is_object()) r.Fail("expected a JSON object");
  r.Has("_comment");
  T::VisitFields(*config, [&](const FieldInfo& f, auto& value) { ReadField(r, f, &value); });
  r.RejectUnknownKeys();
}

template <typename V>
void CheckField(const ConfigPath& where, const FieldInfo& f, const V& value) {
  if constexpr (IsConfig<V>::value) {
    ValidateConfigAt(value, where.Field(f.key));
  } else if constexpr (IsConfigVector<V>::value) {
    const ConfigPath at = where.Field(f.key);
    for (std::size_t i = 0; i < value.size(); ++i) ValidateConfigAt(value[i], at.Index(i));
  } else if constexpr (std::is_enum_v<V>) {
    if (!FindEnumName(value)) where.Fail(f.key, "not a valid value (" + std::to_string(static_cast<long long>(value)) + ")");
  } else if constexpr (std::is_same_v<V, bool>) {
  } else if constexpr (std::is_arithmetic_v<V>) {
    if (f.check.bounded()) {
      const std::string why = f.check.Violation(static_cast<double>(value));
      if (!why.empty()) where.Fail(f.key, why);
    }
  } else if constexpr (std::is_same_v<V, std::string>) {
    const std::string why = f.check.Violation(value);
    if (!why.empty()) where.Fail(f.key, why);
  } else if constexpr (kIsEigen<V> || IsDoubleArray<V>::value || std::is_same_v<V, std::vector<double>>) {
    const auto n = static_cast<std::size_t>(value.size());
    double norm2 = 0;
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = value.data()[i];
      norm2 += x * x;
      finite = finite && std::isfinite(x);
      if (f.check.bounded()) {
        const std::string why = f.check.Violation(x);
        if (!why.empty()) where.Field(f.key).Index(i).Fail(why);
      }
    }
    if (f.check.non_zero && (!finite || !(std::sqrt(norm2) > 1e-9))) where.Fail(f.key, "must be a finite non-zero vector");
  }
}

template <typename V>
nlohmann::json FieldToJson(const V& value) {
  if constexpr (IsConfig<V>::value) {
    nlohmann::json j = nlohmann::json::object();
    V::VisitFields(value, [&](const FieldInfo& f, const auto& v) { j[f.key] = FieldToJson(v); });
    return j;
  } else if constexpr (IsConfigVector<V>::value) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& x : value) a.push_back(FieldToJson(x));
    return a;
  } else if constexpr (std::is_enum_v<V>) {
    const char* name = FindEnumName(value);
    return name ? name : "?";
  } else if constexpr (kIsEigen<V>) {
    return declutter::ToJson(value);
  } else {
    return nlohmann::json(value);
  }
}

template <typename V>
const char* TypeName() {
  if constexpr (IsConfig<V>::value) return "object";
  else if constexpr (IsConfigVector<V>::value) return "array of objects";
  else if constexpr (std::is_enum_v<V> || std::is_same_v<V, std::string>) return "string";
  else if constexpr (std::is_same_v<V, bool>) return "bool";
  else if constexpr (std::is_integral_v<V>) return "integer";
  else if constexpr (std::is_floating_point_v<V>) return "number";
  else if constexpr (std::is_same_v<V, Eigen::Vector2d>) return "[x, y]";
  else if constexpr (std::is_same_v<V, Eigen::Vector3d>) return "[x, y, z]";
  else if constexpr (std::is_same_v<V, Eigen::Vector4d>) return "[4 numbers]";
  else if constexpr (std::is_same_v<V, std::vector<double>> || IsDoubleArray<V>::value) return "array of numbers";
  else if constexpr (kIsStrings<V>) return "array of strings";
  else return "?";
}

}  // namespace config_internal

/// One row of a config's field table: a leaf field or a nested object.
struct ConfigFieldRow {
  std::string key;           ///< dotted key, e.g. "segmentation.voxel_resolution_m", "relaxations[].grasp_clearance_m"
  std::string json_pointer;  ///< where the value sits in ConfigToJson(defaults), e.g. "/relaxations/0/grasp_clearance_m" (empty: not there)
  std::string json_path;     ///< the same as error messages write it, e.g. "$.relaxations[0].grasp_clearance_m"
  std::string type;          ///< "number", "integer", "bool", "string", "[x, y, z]", "object", ...
  std::string unit;          ///< FieldUnit(key)
  nlohmann::json value;      ///< the default
  std::string valid;         ///< FieldCheck::Describe, or the enum's names
  std::string doc;           ///< one line
  FieldCheck check;          ///< valid values (for enums: choices empty, see `valid`)
  bool is_object = false;    ///< a nested config or an array of them (its fields follow as rows)
  std::vector<std::string> choices;  ///< an enum's or string field's names
};

namespace config_internal {

template <typename T>
void CollectRows(const T& config, const std::string& key_prefix, const std::string& pointer_prefix,
                 const std::string& path_prefix, bool in_default, std::vector<ConfigFieldRow>* rows) {
  T::VisitFields(config, [&](const FieldInfo& f, const auto& value) {
    using V = std::decay_t<decltype(value)>;
    ConfigFieldRow row;
    row.key = key_prefix + f.key;
    row.json_pointer = in_default ? pointer_prefix + "/" + f.key : "";
    row.json_path = path_prefix + "." + f.key;
    row.type = TypeName<V>();
    row.unit = FieldUnit(f.key);
    row.value = FieldToJson(value);
    row.doc = f.doc;
    row.check = f.check;
    row.valid = f.check.Describe();
    if constexpr (std::is_enum_v<V>) {
      for (const auto& [v, name] : ConfigEnumNames(V{})) row.choices.push_back(name);
      row.valid = "one of " + EnumChoices<V>();
    } else {
      for (int i = 0; i < f.check.num_choices; ++i) row.choices.push_back(f.check.choices[static_cast<std::size_t>(i)]);
    }
    if constexpr (IsConfig<V>::value) {
      row.is_object = true;
      rows->push_back(row);
      CollectRows(value, row.key + ".", row.json_pointer, row.json_path, in_default, rows);
    } else if constexpr (IsConfigVector<V>::value) {
      row.is_object = true;
      rows->push_back(row);
      // The element's fields: from the first default element where there is one, else defaults.
      const typename V::value_type first = value.empty() ? typename V::value_type{} : value.front();
      CollectRows(first, row.key + "[].", row.json_pointer + "/0", row.json_path + "[0]", in_default && !value.empty(),
                  rows);
    } else {
      rows->push_back(row);
    }
  });
}

}  // namespace config_internal

/// Reads the fields present in `r` over `*config` (absent ones keep their value; unknown keys,
/// wrong types and invalid values throw BadInput naming the file and JSON path), then validates.
template <typename T>
void ReadConfig(const JsonReader& r, T* config) {
  static_assert(config_internal::IsConfig<T>::value, "ReadConfig: T must declare DECLUTTER_CONFIG_FIELDS");
  config_internal::ReadFieldsOnly(r, config);
  const std::string where = r.Where();
  ValidateConfigAt(*config, ConfigPath(where));
}

/// `base` with the fields of `json` read over it (ReadConfig); `source` names the document.
template <typename T>
T ConfigFromJson(const nlohmann::json& json, const std::string& source, T base = T{}) {
  ReadConfig(JsonReader(json, source), &base);
  return base;
}

/// The config in file `path` over the defaults (ConfigFromJson); BadInput names the file and field.
template <typename T>
T LoadConfigFile(const std::string& path) {
  return ConfigFromJson<T>(LoadJsonFile(path), path);
}

/// Every field, as ReadConfig reads it.
template <typename T>
nlohmann::json ConfigToJson(const T& config) {
  static_assert(config_internal::IsConfig<T>::value, "ConfigToJson: T must declare DECLUTTER_CONFIG_FIELDS");
  return config_internal::FieldToJson(config);
}

/// Checks every field's valid values (nested configs included), then T::CheckRelations if T has
/// one; throws BadInput naming the first bad field at `where`.
template <typename T>
void ValidateConfigAt(const T& config, const ConfigPath& where) {
  T::VisitFields(config, [&](const FieldInfo& f, const auto& value) { config_internal::CheckField(where, f, value); });
  if constexpr (config_internal::HasRelations<T>::value) T::CheckRelations(config, where);
}

/// ValidateConfigAt with the config at "`source`: $" (e.g. "IkConfig: $.max_iterations: ...").
template <typename T>
void ValidateConfig(const T& config, const std::string& source) {
  const std::string root = source + ": $";
  ValidateConfigAt(config, ConfigPath(root));
}

/// The field table of `defaults` (nested configs' fields follow their row, keys dotted).
template <typename T>
std::vector<ConfigFieldRow> ConfigFieldRows(const T& defaults = T{}) {
  std::vector<ConfigFieldRow> rows;
  config_internal::CollectRows(defaults, "", "", "$", true, &rows);
  return rows;
}

/// The rows as a text table: key, unit, default, valid values, doc (for `declutter config NAME`).
std::string ConfigHelpText(const std::vector<ConfigFieldRow>& rows);

}  // namespace declutter
