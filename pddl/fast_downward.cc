#include "pddl/fast_downward.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/process.h"
#include "pddl/parser.h"

namespace declutter::pddl {

namespace fs = std::filesystem;

std::string FindFastDownward(const std::string& explicit_path) {
  auto usable = [](const std::string& p) { return !p.empty() && ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); };
  if (!explicit_path.empty()) return usable(explicit_path) ? explicit_path : "";
  if (const char* env = std::getenv("DECLUTTER_FAST_DOWNWARD"); env && *env) return usable(env) ? env : "";
  const char* path = std::getenv("PATH");
  if (!path) return "";
  for (const char* name : {"fast-downward.py", "fast-downward"}) {
    std::istringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
      if (dir.empty()) continue;
      const std::string candidate = dir + "/" + name;
      if (usable(candidate)) return candidate;
    }
  }
  return "";
}

PlanStatus MapFastDownwardExitCode(int code) {
  switch (code) {
    case 0:
    case 1:
    case 2:
    case 3: return PlanStatus::kSolved;
    case 10:
    case 11:
    case 12: return PlanStatus::kUnsolvable;
    case 20:
    case 22: return PlanStatus::kOutOfMemory;
    case 21:
    case 23:
    case 24: return PlanStatus::kTimeout;
    case 31:
    case 33:
    case 36: return PlanStatus::kInvalidInput;
    case 34:
    case 37: return PlanStatus::kUnsupported;
    default: return PlanStatus::kFailed;
  }
}

std::string FastDownwardExitCodeName(int code) {
  switch (code) {
    case 0: return "SUCCESS";
    case 1: return "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY";
    case 2: return "SEARCH_PLAN_FOUND_AND_OUT_OF_TIME";
    case 3: return "SEARCH_PLAN_FOUND_AND_OUT_OF_MEMORY_AND_TIME";
    case 10: return "TRANSLATE_UNSOLVABLE";
    case 11: return "SEARCH_UNSOLVABLE";
    case 12: return "SEARCH_UNSOLVED_INCOMPLETE";
    case 20: return "TRANSLATE_OUT_OF_MEMORY";
    case 21: return "TRANSLATE_OUT_OF_TIME";
    case 22: return "SEARCH_OUT_OF_MEMORY";
    case 23: return "SEARCH_OUT_OF_TIME";
    case 24: return "SEARCH_OUT_OF_MEMORY_AND_TIME";
    case 30: return "TRANSLATE_CRITICAL_ERROR";
    case 31: return "TRANSLATE_INPUT_ERROR";
    case 32: return "SEARCH_CRITICAL_ERROR";
    case 33: return "SEARCH_INPUT_ERROR";
    case 34: return "SEARCH_UNSUPPORTED";
    case 35: return "DRIVER_CRITICAL_ERROR";
    case 36: return "DRIVER_INPUT_ERROR";
    case 37: return "DRIVER_UNSUPPORTED";
    default: return "unknown exit code " + std::to_string(code);
  }
}

ParsedPlan BestFastDownwardPlan(const std::vector<std::pair<std::string, std::string>>& files) {
  ParsedPlan best;
  bool have = false;
  for (const auto& [name, text] : files) {
    ParsedPlan p = ParseSasPlan(text, name);
    const long long c = p.cost.value_or(static_cast<long long>(p.steps.size()));
    if (!have || c < best.cost.value_or(static_cast<long long>(best.steps.size()))) {
      best = std::move(p);
      if (!best.cost) best.cost = c;
      have = true;
    }
  }
  return best;
}

std::pair<std::vector<std::string>, std::vector<std::string>> FastDownwardConfiguration(FastDownwardMode mode) {
  switch (mode) {
    case FastDownwardMode::kOptimal: return {{}, {"--search", "astar(lmcut())"}};
    case FastDownwardMode::kSatisficing: return {{"--alias", "lama-first"}, {}};
    case FastDownwardMode::kAnytime: return {{"--alias", "seq-sat-lama-2011"}, {}};
  }
  return {{}, {}};
}

std::string FastDownwardPlanner::Name() const {
  switch (config_.mode) {
    case FastDownwardMode::kOptimal: return "fast-downward-astar";
    case FastDownwardMode::kSatisficing: return "fast-downward-gbfs";
    case FastDownwardMode::kAnytime: return "fast-downward-anytime";
  }
  return "fast-downward";
}

namespace {

std::string ReadAll(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Keeps a temporary directory for the lifetime of the object.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "declutter-fd-XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw Error("cannot create a temporary directory for Fast Downward: " + std::string(std::strerror(errno)));
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

/// How a child process ended.
struct ChildExit {
  bool killed = false;    ///< still running at the deadline: its process group was killed
  bool exited = false;    ///< exited normally with `code`
  int code = 0;
  int signal = 0;         ///< the signal that ended it (!exited && !killed)
};

/// Runs `args` (args[0] the program) as the leader of its own process group in directory `dir`,
/// stdout and stderr to `log`, and waits at most `deadline_s` (then kills the group).
ChildExit RunChild(const std::vector<std::string>& args, const fs::path& dir, const fs::path& log, double deadline_s) {
  ProcessOptions options;
  options.working_dir = dir.string();
  options.stdout_path = log.string();
  options.stderr_path = log.string();
  options.new_process_group = true;  // the driver starts the translator and the search
  const ProcessStatus s = RunProcess(args, options, deadline_s);
  ChildExit result;
  result.killed = s.timed_out;
  result.exited = s.exited;
  result.code = s.exit_code;
  result.signal = s.signal;
  return result;
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

}  // namespace

std::string FastDownwardVersion(const std::string& program) {
  static std::mutex mutex;
  static std::map<std::string, std::string> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = cache.find(program); it != cache.end()) return it->second;
  std::string version;
  try {
    TempDir dir;
    const ChildExit e = RunChild({program, "--version"}, dir.path, dir.path / "version.log", 10.0);
    const std::string out = ReadAll(dir.path / "version.log");
    const std::string first = Trim(out.substr(0, out.find('\n')));
    if (e.exited && e.code == 0 && !first.empty()) {
      version = first;
    } else {
      version = e.killed ? "unknown (--version did not answer within 10 s)"
                         : "unknown (--version exited " + std::to_string(e.exited ? e.code : -e.signal) + ")";
    }
  } catch (const Error& e) {
    version = std::string("unknown (") + e.what() + ")";
  }
  cache[program] = version;
  return version;
}

nlohmann::json FastDownwardPlanner::Describe() const {
  const std::string program = FindFastDownward(config_.program);
  const auto [before, after] = FastDownwardConfiguration(config_.mode);
  nlohmann::json configuration = nlohmann::json::array();
  for (const auto& a : before) configuration.push_back(a);
  for (const auto& a : after) configuration.push_back(a);
  const bool expanded = config_.mode == FastDownwardMode::kOptimal;
  static const char* kSearch[] = {"astar", "gbfs", "anytime"};
  return {{"backend", "fast-downward"},
          {"name", Name()},
          {"search", kSearch[static_cast<int>(config_.mode)]},
          {"optimal", Optimal()},
          {"program", program},
          {"version", program.empty() ? std::string("not found") : FastDownwardVersion(program)},
          {"configuration", configuration},
          {"encoding", expanded ? "expanded" : "lifted"},
          {"encoding_note", expanded ? "objects as constants, quantifiers and (when p (not p)) effects written out: no axioms "
                                       "or conditional effects, which LM-cut refuses (exit 34)"
                                     : "the domain as written: lama's heuristics (h^FF, landmarks) accept the axioms that "
                                       "Fast Downward makes of its quantified negative preconditions"}};
}

PlanResult FastDownwardPlanner::Solve(const PlanningInput& input, const SearchLimits& limits) {
  const auto start = std::chrono::steady_clock::now();
  PlanResult result;
  const std::string program = FindFastDownward(config_.program);
  if (program.empty()) {
    result.status = PlanStatus::kUnavailable;
    result.message = config_.program.empty()
                         ? "Fast Downward is not installed: no fast-downward.py (or fast-downward) on PATH and "
                           "DECLUTTER_FAST_DOWNWARD is not set (build it from https://www.fast-downward.org and pass "
                           "--fast-downward PATH/fast-downward.py, see README \"Fast Downward\")"
                         : "Fast Downward not found at '" + config_.program + "' (not an executable file)";
    return result;
  }
  ValidateConfig(limits, "SearchLimits");
  std::string domain = input.domain_text, problem = input.problem_text;
  try {
    const PddlDomain d = ParseDomain(input.domain_text, input.domain_file);
    const PddlProblem p = ParseProblem(input.problem_text, input.problem_file, d);
    if (config_.mode == FastDownwardMode::kOptimal) {
      ExpandedPddl e = WriteExpandedPddl(d, p);
      domain = std::move(e.domain);
      problem = std::move(e.problem);
    }
  } catch (const BadInput& e) {
    result.status = PlanStatus::kInvalidInput;
    result.message = e.what();
    return result;
  }
  TempDir dir;
  {
    std::ofstream(dir.path / "domain.pddl") << domain;
    std::ofstream(dir.path / "problem.pddl") << problem;
  }
  const int limit_s = std::max(1, static_cast<int>(std::ceil(limits.time_limit_s)));
  std::vector<std::string> args = {program, "--plan-file", "sas_plan", "--overall-time-limit", std::to_string(limit_s) + "s",
                                   "--overall-memory-limit", std::to_string(limits.memory_limit_mb) + "M"};
  const auto [before, after] = FastDownwardConfiguration(config_.mode);
  args.insert(args.end(), before.begin(), before.end());
  args.insert(args.end(), {"domain.pddl", "problem.pddl"});
  args.insert(args.end(), after.begin(), after.end());

  ChildExit e;
  try {
    e = RunChild(args, dir.path, dir.path / "fd.log", limit_s + config_.kill_grace_s);
  } catch (const Error& ex) {  // it could not be started
    result.status = PlanStatus::kFailed;
    result.message = "could not execute '" + program + "': " + ex.what();
    return result;
  }
  result.total_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string log = ReadAll(dir.path / "fd.log");
  const std::string log_tail = log.size() > 2000 ? log.substr(log.size() - 2000) : log;
  if (e.killed) {
    result.status = PlanStatus::kTimeout;
    result.message = "Fast Downward did not stop within the time limit and was killed";
    return result;
  }
  if (!e.exited) {
    result.status = PlanStatus::kFailed;
    result.message = "Fast Downward died from signal " + std::to_string(e.signal) + "\n" + log_tail;
    return result;
  }
  const int code = e.code;
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& entry : fs::directory_iterator(dir.path)) {
    const std::string name = entry.path().filename().string();
    if (name == "sas_plan" || name.rfind("sas_plan.", 0) == 0) files.emplace_back(name, ReadAll(entry.path()));
  }
  std::sort(files.begin(), files.end());
  result.status = MapFastDownwardExitCode(code);
  result.message = "Fast Downward exit code " + std::to_string(code) + " (" + FastDownwardExitCodeName(code) + ")";
  // A single anytime configuration stopped by its limit exits 22-24 even where it wrote plans
  // (driver/run_components.py); those plans are as good as the ones of exit codes 1-3.
  const bool limit_with_plans = (code == 22 || code == 23 || code == 24) && !files.empty();
  if (limit_with_plans) result.status = PlanStatus::kSolved;
  if (result.status != PlanStatus::kSolved) {
    result.message += "\n" + log_tail;
    return result;
  }
  if (files.empty()) {
    result.status = PlanStatus::kFailed;
    result.message += ": but no sas_plan file was written\n" + log_tail;
    return result;
  }
  try {
    ParsedPlan plan = BestFastDownwardPlan(files);
    result.steps = std::move(plan.steps);
    result.cost = plan.cost.value_or(static_cast<long long>(result.steps.size()));
  } catch (const BadInput& ex) {
    result.status = PlanStatus::kFailed;
    result.message += std::string(": unreadable plan: ") + ex.what();
    return result;
  }
  result.proven_optimal = config_.mode == FastDownwardMode::kOptimal && code == 0;
  return result;
}

}  // namespace declutter::pddl
