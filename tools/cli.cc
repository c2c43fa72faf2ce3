#include "tools/cli.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "common/error.h"

namespace declutter::tools {

Args::Args(const std::vector<std::string>& tokens, const std::vector<OptionSpec>& spec, const std::string& command)
    : command_(command) {
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    const std::string& t = tokens[i];
    if (t.size() > 2 && t.compare(0, 2, "--") == 0) {
      std::string name = t.substr(2), value;
      bool inline_value = false;
      if (const auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      const OptionSpec* found = nullptr;
      for (const auto& s : spec)
        if (s.name == name) found = &s;
      if (!found) Fail("unknown option --" + name);
      if (found->takes_value) {
        if (!inline_value) {
          if (i + 1 >= tokens.size()) Fail("option --" + name + " needs a value");
          value = tokens[++i];
        }
      } else if (inline_value) {
        Fail("option --" + name + " takes no value");
      }
      if (values_.count(name)) Fail("option --" + name + " given twice");
      values_[name] = value;
    } else if (t == "-h") {
      values_["help"] = "";
    } else {
      positional_.push_back(t);
    }
  }
}

void Args::Fail(const std::string& message) const {
  throw BadInput("declutter " + command_ + ": " + message + " (see 'declutter " + command_ + " --help')");
}

std::string Args::Str(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::string Args::RequiredStr(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) Fail("missing required option --" + name);
  return it->second;
}

double Args::Double(const std::string& name, double fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const double v = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0') Fail("--" + name + " expects a number, got '" + it->second + "'");
  return v;
}

std::int64_t Args::Int(const std::string& name, std::int64_t fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const long long v = std::strtoll(it->second.c_str(), &end, 10);
  if (it->second.empty() || *end != '\0') Fail("--" + name + " expects an integer, got '" + it->second + "'");
  return v;
}

std::int64_t Args::IntInRange(const std::string& name, std::int64_t fallback, std::int64_t lo, std::int64_t hi) const {
  const std::int64_t v = Int(name, fallback);
  if (v < lo || v > hi)
    Fail("--" + name + " must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
  return v;
}

std::uint64_t Args::Seed(const std::string& name, std::uint64_t fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(it->second.c_str(), &end, 10);
  if (it->second.empty() || it->second[0] == '-' || *end != '\0')
    Fail("--" + name + " expects a non-negative integer seed, got '" + it->second + "'");
  return v;
}

std::pair<std::int64_t, std::int64_t> Args::Range(const std::string& name,
                                                  std::pair<std::int64_t, std::int64_t> fallback) const {
  auto it = values_.find(name);
  if (it == values_.end()) return fallback;
  const std::string& s = it->second;
  const auto dots = s.find("..");
  auto parse = [&](const std::string& part) {
    char* end = nullptr;
    const long long v = std::strtoll(part.c_str(), &end, 10);
    if (part.empty() || *end != '\0') Fail("--" + name + " expects A..B or N, got '" + s + "'");
    return static_cast<std::int64_t>(v);
  };
  if (dots == std::string::npos) {
    const auto v = parse(s);
    return {v, v};
  }
  const auto a = parse(s.substr(0, dots)), b = parse(s.substr(dots + 2));
  if (a > b) Fail("--" + name + " range " + s + " is empty");
  return {a, b};
}

std::string Args::Choice(const std::string& name, const std::string& fallback,
                         const std::vector<std::string>& choices) const {
  const std::string v = Str(name, fallback);
  for (const auto& c : choices)
    if (c == v) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : "|") + c;
  Fail("--" + name + " must be one of " + list + ", got '" + v + "'");
}

void Args::RequirePositional(std::size_t n, const std::string& what) const {
  if (positional_.size() != n)
    Fail("expected " + what + " (" + std::to_string(n) + " argument" + (n == 1 ? "" : "s") + "), got " +
         std::to_string(positional_.size()));
}

namespace {
std::map<std::string, Command>& CommandRegistry() {
  static std::map<std::string, Command> registry;
  return registry;
}
std::map<std::string, Bench>& BenchRegistry() {
  static std::map<std::string, Bench> registry;
  return registry;
}
}  // namespace

bool RegisterCommand(Command command) {
  auto name = command.name;
  CommandRegistry().emplace(std::move(name), std::move(command));
  return true;
}

bool RegisterBench(Bench bench) {
  auto name = bench.name;
  BenchRegistry().emplace(std::move(name), std::move(bench));
  return true;
}

const std::map<std::string, Command>& Commands() { return CommandRegistry(); }
const std::map<std::string, Bench>& Benches() { return BenchRegistry(); }

std::vector<std::string> TakeRosArguments(std::vector<std::string>* tokens) {
  std::vector<std::string> ros, rest;
  for (const std::string& t : *tokens) {
    const std::size_t at = t.find(":=");
    if (at == std::string::npos || t.rfind("--", 0) == 0) {
      rest.push_back(t);
      continue;
    }
    if (at == 0 || at + 2 == t.size())
      throw BadInput("ROS argument '" + t + "': expected NAME:=VALUE (e.g. __name:=other, /joint_states:=/wam/joint_states)");
    ros.push_back(t);
  }
  *tokens = rest;
  return ros;
}

bool WantsHelp(const std::vector<std::string>& args) {
  for (const auto& a : args)
    if (a == "--help" || a == "-h") return true;
  return false;
}

void PrintProgress(const std::string& label, std::size_t done, std::size_t total, double elapsed_s) {
  const bool tty = isatty(STDERR_FILENO);
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  std::ostringstream os;
  os << label << " [" << std::string(filled, '#') << std::string(width - filled, ' ') << "] " << done << "/" << total;
  if (done > 0 && done < total) {
    const double eta = elapsed_s / done * (total - done);
    os << "  ETA " << static_cast<long>(eta + 0.5) << " s";
  } else if (done == total) {
    os << "  done in " << static_cast<long>(elapsed_s + 0.5) << " s";
  }
  std::fprintf(stderr, tty ? "\r%s\033[K" : "%s\n", os.str().c_str());
  if (tty && done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace declutter::tools
