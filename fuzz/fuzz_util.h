#pragma once
// Shared plumbing of the libFuzzer harnesses (fuzz/*_fuzz.cc, README "Sanitizers and fuzzing").
//
// The contract each harness checks besides memory safety and undefined behaviour: a loader of user
// input either accepts the input or throws declutter::BadInput (the CLI's exit code 2). Any other
// exception escaping from it (a bare declutter::Error, nlohmann::json's type_error, std::out_of_range,
// ...) would reach the user as exit code 1, "internal error", and is a finding: the harness aborts.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <typeinfo>

#include "common/error.h"

namespace declutter::fuzz {

/// Runs `f`; BadInput is the expected rejection, anything else aborts with what was thrown.
template <typename F>
void ExpectAcceptOrBadInput(const char* what, F&& f) {
  try {
    f();
  } catch (const BadInput&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s threw %s, not BadInput: %s\n", what, typeid(e).name(), e.what());
    std::abort();
  }
}

/// A scratch file of this process (for loaders that read a path), rewritten per input.
inline std::string ScratchPath(const std::string& name) {
  const char* tmp = std::getenv("TMPDIR");
  return std::string(tmp && *tmp ? tmp : "/tmp") + "/declutter_fuzz_" + std::to_string(getpid()) + "_" + name;
}

inline void WriteBytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot write scratch file %s\n", path.c_str());
    std::abort();
  }
}

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace declutter::fuzz
