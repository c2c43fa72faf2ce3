#pragma once
/// @file
/// Stable content hashes (FNV-1a, 64 bit) for configuration and scene fingerprints in records.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace declutter {

/// FNV-1a 64-bit hash of `bytes`; the same bytes give the same value on every platform.
inline std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

/// `Fnv1a64(bytes)` as 16 lower-case hex digits.
inline std::string HashHex(std::string_view bytes) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(Fnv1a64(bytes)));
  return buf;
}

}  // namespace declutter
