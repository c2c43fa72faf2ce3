#pragma once
/// @file
/// Errors and checks shared by every module (house rule 4).
///
/// - `BadInput`: the caller's input (file, config, CLI argument, PDDL text) is wrong. The message names
///   what and where (a file, a JSON path, a line). The CLI maps it to `ExitCode::kBadInput`.
/// - `OutputError`: an output file could not be written (disk full, read-only folder). The CLI
///   reports it as such (exit code 1, "cannot write ...").
/// - `Error`: everything else that must stop the current operation (an internal invariant broke, a
///   library failed). The CLI maps it to `ExitCode::kInternalError`.
/// Expected outcomes (no plan, IK failure, object fell) are status values, never exceptions.

#include <sstream>
#include <stdexcept>
#include <string>

namespace declutter {

/// An operation failed for a reason other than bad input.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The input is malformed or out of range; `what()` names the input and the offending value.
class BadInput : public Error {
 public:
  using Error::Error;
};

/// An output file could not be written (disk full, read-only or vanished folder); `what()` names the
/// file and the system's reason. Whatever was written before stays (records are replaced atomically).
class OutputError : public Error {
 public:
  using Error::Error;
};

namespace internal {
inline void AppendValues(std::ostringstream*) {}
template <typename T, typename... Rest>
void AppendValues(std::ostringstream* os, const T& value, const Rest&... rest) {
  *os << " [" << value << "]";
  AppendValues(os, rest...);
}
template <typename E, typename... Values>
[[noreturn]] void Throw(const char* condition, const char* file, int line, const Values&... values) {
  std::ostringstream os;
  os << "check failed: " << condition << " (" << file << ":" << line << ")";
  AppendValues(&os, values...);
  throw E(os.str());
}
}  // namespace internal

}  // namespace declutter

/// Throws `declutter::BadInput` naming the condition and the offending values unless `cond` holds.
/// For caller mistakes: `DECLUTTER_THROW_UNLESS(q.size() == 7, q.size());`
#define DECLUTTER_THROW_UNLESS(cond, ...)                                                         \
  do {                                                                                            \
    if (!(cond)) ::declutter::internal::Throw<::declutter::BadInput>(#cond, __FILE__, __LINE__, ##__VA_ARGS__); \
  } while (0)

/// Always-on internal invariant: throws `declutter::Error` unless `cond` holds.
#define DECLUTTER_DEMAND(cond, ...)                                                               \
  do {                                                                                            \
    if (!(cond)) ::declutter::internal::Throw<::declutter::Error>(#cond, __FILE__, __LINE__, ##__VA_ARGS__); \
  } while (0)
