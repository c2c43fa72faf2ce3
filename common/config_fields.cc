#include "common/config_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace declutter {

namespace config_internal {

std::string Quoted(const std::string& s) { return "\"" + s + "\""; }

std::string Number(double v) {
  if (v == M_PI) return "pi";
  if (v == M_PI / 2) return "pi/2";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace config_internal

using config_internal::Number;
using config_internal::Quoted;

std::string FieldCheck::Describe() const {
  std::string out;
  if (num_choices > 0) {
    out = "one of ";
    for (int i = 0; i < num_choices; ++i) out += (i ? ", " : "") + Quoted(choices[static_cast<std::size_t>(i)]);
  } else if (std::isfinite(lo) && std::isfinite(hi)) {
    out = std::string("in ") + (lo_open ? "(" : "[") + Number(lo) + ", " + Number(hi) + (hi_open ? ")" : "]");
  } else if (std::isfinite(lo)) {
    out = (lo_open ? "> " : ">= ") + Number(lo);
  } else if (std::isfinite(hi)) {
    out = (hi_open ? "< " : "<= ") + Number(hi);
  }
  if (non_zero) out += out.empty() ? "non-zero" : ", non-zero";
  if (required) out += out.empty() ? "required" : " (required)";
  return out;
}

std::string FieldCheck::Violation(double v) const {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (ok) return "";
  return "must be " + Describe() + " (got " + Number(v) + ")";
}

std::string FieldCheck::Violation(const std::string& s) const {
  if (num_choices == 0) return "";
  for (int i = 0; i < num_choices; ++i)
    if (s == choices[static_cast<std::size_t>(i)]) return "";
  return "must be " + Describe() + " (got " + Quoted(s) + ")";
}

std::string FieldUnit(const std::string& key) {
  // Longest suffix first: "_rad_per_s2" before "_s2"... and "_per_s" forms before "_s".
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_rad_per_s2", "rad/s^2"}, {"_m_per_s2", "m/s^2"}, {"_rad_per_s", "rad/s"}, {"_m_per_s", "m/s"}, {"_mps", "m/s"},
      {"_per_m", "1/m"},          {"_per_s", "1/s"},      {"_rad", "rad"},         {"_deg", "deg"},
      {"_ms", "ms"},              {"_mm", "mm"},          {"_px", "px"},           {"_hz", "Hz"},
      {"_kg", "kg"},              {"_n", "N"},            {"_nm", "N m"},          {"_m", "m"},
      {"_s", "s"},
  };
  for (const auto& [suffix, unit] : kSuffixes) {
    const std::string s = suffix;
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) return unit;
  }
  return "";
}

std::string ConfigPath::Str() const {
  if (root_) return *root_;
  std::string out = parent_->Str();
  if (key_) return out + "." + key_;
  return out + "[" + std::to_string(index_) + "]";
}

void ConfigPath::Fail(const std::string& message) const { throw BadInput(Str() + ": " + message); }

std::string ConfigHelpText(const std::vector<ConfigFieldRow>& rows) {
  std::size_t key_w = 3, unit_w = 4, value_w = 7;
  std::vector<std::string> values;
  for (const ConfigFieldRow& r : rows) {
    std::string v = r.is_object && !r.value.is_array() ? "" : r.value.dump();
    if (v.size() > 40) v = v.substr(0, 37) + "...";
    values.push_back(v);
    key_w = std::max(key_w, r.key.size());
    unit_w = std::max(unit_w, r.unit.size());
    value_w = std::max(value_w, v.size());
  }
  const auto pad = [](const std::string& s, std::size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
  std::ostringstream os;
  os << pad("key", key_w) << "  " << pad("unit", unit_w) << "  " << pad("default", value_w) << "  valid values; meaning\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ConfigFieldRow& r = rows[i];
    const std::string what = r.is_object ? "(" + r.type + ") " + r.doc : r.valid.empty() ? r.doc : r.valid + "; " + r.doc;
    os << pad(r.key, key_w) << "  " << pad(r.unit, unit_w) << "  " << pad(values[i], value_w) << "  " << what << "\n";
  }
  return os.str();
}

}  // namespace declutter
