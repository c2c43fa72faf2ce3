// `declutter batch` and `declutter merge`: many seeded random episodes, in parallel processes, with
// a progress bar, one line per episode in results.jsonl, and a summary table. A batch directory is
// resumable: a re-run runs only the episodes without a finished record. `merge` combines batch or
// shard directories (rejecting duplicate seeds and different configurations) and compares two arms.

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "common/error.h"
#include "common/hash.h"
#include "common/json_reader.h"
#include "common/process.h"
#include "common/paths.h"
#include "common/rng.h"
#include "common/stats.h"
#include "control/executor.h"
#include "tools/batch_dir.h"
#include "tools/batch_summary.h"
#include "tools/cli.h"
#include "tools/episode_faults.h"
#include "tools/planner_check.h"
#include "tools/episode_output.h"

namespace declutter::tools {
namespace {

constexpr const char* kBatchHelp =
    "usage: declutter batch --count K --objects A..B --seed S --out DIR [--jobs J] [--shard I/N]\n"
    "                       [--episode-timeout SEC] [--retry-failed] [run options]\n\n"
    "Runs K seeded random clearing episodes (each a `declutter run --random N --seed S_i` in its own\n"
    "process, so a crash ends one episode, not the batch). Episode i (0-based) uses seed S + i and a\n"
    "number of objects drawn from A..B with that seed. Every episode adds one JSON line to\n"
    "DIR/results.jsonl; its record is in DIR/episodes/seed_<S_i>/. DIR/batch.json holds the batch's\n"
    "configuration and its hash. At the end the summary table (rates with 95% intervals) is printed\n"
    "and written to DIR/summary.json.\n\n"
    "Resumable: running the same command into the same DIR again runs only the episodes without a\n"
    "finished record (those never started, or interrupted when the batch itself was killed); an\n"
    "episode that crashed or was killed on its time-out is re-run only with --retry-failed (its old\n"
    "line moves to DIR/results.replaced.jsonl, its old directory to seed_<S_i>.prev_<n>). results.jsonl\n"
    "never holds two lines for one seed. A re-run with other options than DIR/batch.json records is\n"
    "refused (use another --out).\n\n"
    "options:\n"
    "  --count K              number of episodes (required, 1..100000)\n"
    "  --objects A..B         objects per scene (default 3..10; within 1..20)\n"
    "  --seed S               first seed (default 0)\n"
    "  --out DIR              output directory (required; created)\n"
    "  --jobs J               episodes run in parallel (default 1)\n"
    "  --shard I/N            run only episodes with i % N == I (0 <= I < N), for job arrays\n"
    "                         (tools/slurm/: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT, one\n"
    "                         DIR per shard); combine the shards' outputs with `declutter merge`\n"
    "  --episode-timeout SEC  kill an episode's process after SEC wall seconds (default 900)\n"
    "  --retry-failed         also re-run episodes recorded as crashed or killed\n"
    "run options passed to every episode (see `declutter run --help`): --planner, --search,\n"
    "  --fast-downward (--planner fast-downward where no Fast Downward is found: exit 6 before any\n"
    "  episode starts),\n"
    "  --perception, --push, --max-actions, --noise, --config / --executor-config FILE,\n"
    "  --kinect-config FILE, --generator-config FILE, --too-wide, --object-set, --images, --video.\n"
    "  Their values (and the config files' contents, validated before the first episode) make the\n"
    "  configuration hash; --images and --video do not change results and are left out of it.\n\n"
    "exit codes: 0 every episode finished (any outcome); 1 some episode crashed or was killed;\n"
    "            2 bad input (also: an episode rejected the run options; DIR holds another\n"
    "            configuration; another batch is writing DIR); 6 an episode needs a missing tool;\n"
    "            143 the batch was terminated (SIGTERM; re-run to complete it)\n\n"
    "example:\n"
    "  declutter batch --count 100 --objects 3..10 --seed 0 --jobs 2 --out batches/b0\n";

constexpr const char* kMergeHelp =
    "usage: declutter merge DIR... [--out DIR]\n"
    "       declutter merge --compare A B\n\n"
    "Combines the results of several batch (or shard) directories into one summary table (rates with\n"
    "95% intervals: Wilson per object, bootstrap over scenes with a fixed seed); with --out, also\n"
    "writes the merged results.jsonl (sorted by seed), batch.json and summary.json there.\n"
    "Refused (exit 2): a seed present twice, or directories run with different configurations (their\n"
    "batch.json config hashes, or the episodes' effective executor/sensor config hashes, differ): the\n"
    "message names the directories and what differs. Every started episode is counted (crashed,\n"
    "killed and interrupted ones with their objects as not removed). Episodes that a directory's\n"
    "batch.json expects but that have no line are listed per directory; then merge exits 7 after\n"
    "writing what it has (re-run the batch or resubmit the array task to complete them).\n\n"
    "--compare A B: a paired per-seed comparison of two arms (batch or merged directories) run on\n"
    "the same seeds with different options: objects removed, actions and disturbances per scene, the\n"
    "mean paired difference B - A and its 95% bootstrap interval over the paired seeds. Seeds present\n"
    "in one arm only are named and left out.\n\n"
    "examples:\n"
    "  declutter merge out/shard_0 out/shard_1 out/shard_2 out/shard_3 --out out/merged\n"
    "  declutter merge --compare exp/grasp_only exp/push_grasp\n";

struct Job {
  int index = 0;
  std::uint64_t seed = 0;
  int objects = 0;
  std::string dir;  // relative to the batch directory
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
};

std::string SelfExe() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw Error("cannot find the declutter executable (/proc/self/exe)");
  buf[n] = '\0';
  return buf;
}


// The results.jsonl line of an ended episode, from its record (or the way it died).
nlohmann::json ResultLine(const Job& job, const std::string& out, const std::string& config_hash,
                          const ProcessStatus& status, bool killed, double wall_s) {
  nlohmann::json line = {{"index", job.index}, {"seed", job.seed}, {"objects", job.objects}, {"dir", job.dir},
                         {"config_hash", config_hash}, {"process_wall_time_s", wall_s}};
  if (killed) {
    line["outcome"] = "killed_timeout";
  } else if (!status.exited) {
    line["outcome"] = "crashed";
    line["signal"] = status.signal;
  } else {
    line["exit_code"] = status.exit_code;
  }
  const std::string record = out + "/" + job.dir + "/episode.json";
  std::ifstream in(record);
  if (in) {
    try {
      const nlohmann::json j = LoadJsonFile(record);
      if (!line.contains("outcome")) line["outcome"] = j.value("outcome", std::string("unknown"));
      if (j.contains("metrics")) line["metrics"] = j["metrics"];
      AddRecordFingerprints(j, &line);
    } catch (const BadInput&) {
      if (!line.contains("outcome")) line["outcome"] = "unreadable_record";
    }
  } else if (!line.contains("outcome")) {
    line["outcome"] = "no_record";
  }
  ClassifyUnfinishedEpisode(out + "/" + job.dir, &line);  // hardening: write errors, bad input, crashes (episode_faults.h)
  return line;
}

volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void OnStopSignal(int sig) { g_stop_signal = sig; }

// Holds an exclusive lock on DIR/.lock for the batch's lifetime (two batches never write one DIR).
class DirLock {
 public:
  explicit DirLock(const std::string& dir) {
    const std::string path = dir + "/.lock";
    fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(path + ": cannot create the batch lock");
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      throw BadInput(dir + ": another `declutter batch` is writing this directory (lock " + path + " held)");
    }
  }
  ~DirLock() { close(fd_); }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

bool Exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

// Moves an earlier attempt's episode directory aside (seed_S.prev_1, .prev_2, ...): nothing recorded is lost.
void MoveAside(const std::string& path) {
  if (!Exists(path)) return;
  for (int k = 1; k < 10000; ++k) {
    const std::string to = path + ".prev_" + std::to_string(k);
    if (Exists(to)) continue;
    if (std::rename(path.c_str(), to.c_str()) != 0) throw Error(path + ": cannot move the earlier attempt to " + to);
    return;
  }
  throw Error(path + ": too many earlier attempts");
}

std::string LogTail(const std::string& path, std::size_t max_chars) {
  std::string text;
  try {
    text = ReadTextFile(path);
  } catch (const Error&) {
    return "";
  }
  return text.size() > max_chars ? text.substr(text.size() - max_chars) : text;
}

}  // namespace

BatchSummary RunEpisodesBatch(const BatchOptions& options) {
  if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards)
    throw BadInput("declutter batch: bad shard " + std::to_string(options.shard) + "/" + std::to_string(options.shards));
  MakeDirectories(options.out + "/episodes");
  const DirLock lock(options.out);
  const nlohmann::json config = BatchConfig(options);
  const std::string config_hash = HashHex(config.dump());
  nlohmann::json batch = {{"format", kBatchFormat},
                          {"config", config},
                          {"config_hash", config_hash},
                          {"objects", {options.objects_min, options.objects_max}},
                          {"parts", {{{"seed", options.seed}, {"count", options.count}, {"shard", options.shard},
                                      {"shards", options.shards}}}},
                          {"run_options", options.run_options},
                          {"build_revision", BuildRevision()}};
  const std::string batch_path = options.out + "/batch.json";
  if (Exists(batch_path)) {
    const nlohmann::json old = LoadJsonFile(batch_path);
    CheckSameBatch(old, batch, options.out);
  }
  WriteTextFile(batch_path, batch.dump(2) + "\n");

  // What is already recorded: one line per seed (a torn last line, from a batch killed while writing
  // it, is dropped: its episode runs again).
  const std::string results_path = options.out + "/results.jsonl";
  std::vector<nlohmann::json> lines = ReadResultsLines(results_path, /*tolerate_torn_tail=*/true);
  std::map<std::uint64_t, std::size_t> line_of_seed;
  std::vector<nlohmann::json> replaced;
  std::vector<nlohmann::json> kept;
  for (auto& line : lines) {
    const std::uint64_t seed = line.value("seed", std::uint64_t{0});
    auto it = line_of_seed.find(seed);
    if (it != line_of_seed.end()) {  // an older build's duplicate: keep the latest line
      replaced.push_back(kept[it->second]);
      kept[it->second] = line;
    } else {
      line_of_seed[seed] = kept.size();
      kept.push_back(line);
    }
  }
  std::vector<Job> pending;
  int already_finished = 0, failed_kept = 0, retried = 0;
  std::set<std::uint64_t> rerun;
  for (int i = 0; i < options.count; ++i) {
    if (i % options.shards != options.shard) continue;
    Job job;
    job.index = i;
    job.seed = options.seed + static_cast<std::uint64_t>(i);
    job.objects = ObjectsForSeed(job.seed, options.objects_min, options.objects_max);
    job.dir = "episodes/seed_" + std::to_string(job.seed);
    auto it = line_of_seed.find(job.seed);
    if (it != line_of_seed.end()) {
      if (TallyLine(kept[it->second]).finished) {
        ++already_finished;
        continue;
      }
      if (!options.retry_failed) {
        ++failed_kept;
        continue;
      }
      ++retried;
      rerun.insert(job.seed);
    }
    pending.push_back(job);
  }
  const bool torn = lines.size() != CountNonEmptyLines(results_path);
  if (!rerun.empty() || !replaced.empty() || torn) {
    std::string text;
    for (const auto& line : kept) {
      if (rerun.count(line.value("seed", std::uint64_t{0}))) {
        replaced.push_back(line);
      } else {
        text += line.dump() + "\n";
      }
    }
    if (!replaced.empty()) {
      std::ofstream history(options.out + "/results.replaced.jsonl", std::ios::app);
      for (const auto& line : replaced) history << line.dump() << "\n";
      if (!history) throw Error(options.out + "/results.replaced.jsonl: cannot write");
    }
    WriteTextFile(results_path, text);
  }
  if (already_finished + failed_kept > 0)
    std::fprintf(stderr,
                 "batch: %s: resuming: %d episode(s) already finished, %d failed one(s) kept%s, %d to run\n",
                 options.out.c_str(), already_finished, failed_kept,
                 failed_kept > 0 ? " (--retry-failed re-runs them)" : "", static_cast<int>(pending.size()));
  if (retried > 0) std::fprintf(stderr, "batch: %s: re-running %d failed episode(s)\n", options.out.c_str(), retried);

  const std::string exe = SelfExe();
  std::ofstream results(results_path, std::ios::app);
  if (!results) throw Error(results_path + ": cannot open for writing");

  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_term {}, old_int {};
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGINT, &sa, &old_int);
  g_stop_signal = 0;

  struct Running {
    Job job;
    Process process;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0, done = 0, written = 0;
  std::vector<std::string> refused_dirs;
  std::chrono::steady_clock::time_point stop_since;
  bool stop_seen = false;
  std::string abort_message;
  int abort_code = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&](std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  };
  auto finish = [&](const Job& job, const ProcessStatus& status, bool killed) {
    ++done;
    if (!killed && !status.exited && (status.signal == SIGTERM || status.signal == SIGINT || status.signal == SIGHUP)) {
      // Stopped from outside (scancel, Ctrl-C): not a verdict on the episode. No line: it counts as
      // interrupted and runs again on the next run of the batch.
      return;
    }
    if (!killed && status.exited &&
        (status.exit_code == static_cast<int>(ExitCode::kBadInput) ||
         status.exit_code == static_cast<int>(ExitCode::kUnavailable)) &&
        !Exists(options.out + "/" + job.dir + "/episode.json")) {
      // The episode refused its options before it started: every other episode would too.
      refused_dirs.push_back(options.out + "/" + job.dir);
      if (abort_message.empty()) {
        abort_code = status.exit_code;
        abort_message = "episode seed " + std::to_string(job.seed) + " (" + options.out + "/" + job.dir +
                        "/log.txt) refused the run options:\n" + LogTail(options.out + "/" + job.dir + "/log.txt", 2000);
      }
      return;
    }
    const nlohmann::json line = ResultLine(job, options.out, config_hash, status, killed, elapsed(job.start));
    results << line.dump() << "\n" << std::flush;
    // hardening: a line that cannot be appended (disk full) stops the batch with what is recorded so
    // far; the episodes still running are stopped (their records stay in their folders).
    if (!results) {
      for (const auto& [pid, running_job] : running) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
      throw OutputError(results_path + ": cannot append the line of episode seed " + std::to_string(job.seed) + " (" +
                        (FileSystemFull(options.out) ? "disk full" : "write error") + ")");
    }
    ++written;
    PrintProgress("batch", done, pending.size(), elapsed(t0));
  };
  PrintProgress("batch", 0, pending.size(), 0.0);
  while (done < next || next < pending.size()) {
    const bool stopping = g_stop_signal != 0 || !abort_message.empty();
    if (stopping && running.empty()) break;
    while (!stopping && running.size() < static_cast<std::size_t>(options.jobs) && next < pending.size()) {
      Job job = pending[next++];
      const std::string dir = options.out + "/" + job.dir;
      MoveAside(dir);
      MakeDirectories(dir);
      std::vector<std::string> argv = {exe,      "run", "--random", std::to_string(job.objects), "--seed",
                                       std::to_string(job.seed), "--out", dir};
      argv.insert(argv.end(), options.run_options.begin(), options.run_options.end());
      job.start = std::chrono::steady_clock::now();
      ProcessOptions io;
      io.stdout_path = dir + "/log.txt";
      io.stderr_path = io.stdout_path;
      Process process(argv, io);
      job.pid = process.pid();
      running.emplace(job.pid, Running{job, std::move(process)});
    }
    if (g_stop_signal != 0) {
      // Stop the episodes: SIGTERM, and SIGKILL for any still running 5 s later.
      if (!stop_seen) {
        stop_seen = true;
        stop_since = std::chrono::steady_clock::now();
        for (auto& [pid, r] : running) r.process.Kill(SIGTERM);
      } else if (elapsed(stop_since) > 5.0) {
        for (auto& [pid, r] : running) r.process.Kill(SIGKILL);
      }
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      if (const auto status = it->second.process.Poll()) {
        const Job job = it->second.job;
        it = running.erase(it);
        finish(job, *status, false);
        reaped = true;
      } else if (elapsed(it->second.job.start) > options.episode_timeout_s) {
        it->second.process.Kill(SIGKILL);  // reaps the child
        const ProcessStatus status = it->second.process.Wait();
        const Job job = it->second.job;
        it = running.erase(it);
        finish(job, status, true);
        reaped = true;
      } else {
        ++it;
      }
    }
    if (reaped) continue;
    if (running.empty() && next >= pending.size()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  results.close();
  sigaction(SIGTERM, &old_term, nullptr);
  sigaction(SIGINT, &old_int, nullptr);

  // Refused episodes ran nothing: their directories move aside (their logs stay, as seed_S.prev_N).
  for (const auto& dir : refused_dirs) MoveAside(dir);
  // The summary covers the whole directory: earlier runs' lines and interrupted episodes included.
  const BatchDir loaded = LoadBatchDir(options.out);
  BatchSummary summary;
  for (const auto& line : loaded.lines) AddEpisode(line, &summary);
  nlohmann::json summary_json = SummaryJson(summary);
  summary_json["config_hash"] = config_hash;
  WriteTextFile(options.out + "/summary.json", summary_json.dump(2) + "\n");
  if (!abort_message.empty()) {
    // Nothing recorded: the directory is left as if this run had not happened, so that the same
    // --out can be used with corrected options.
    if (CountNonEmptyLines(results_path) == 0) {
      std::remove(batch_path.c_str());
      std::remove((options.out + "/summary.json").c_str());
    }
    if (abort_code == static_cast<int>(ExitCode::kUnavailable)) {
      std::fprintf(stderr, "declutter batch: %s\n", abort_message.c_str());
      std::exit(static_cast<int>(ExitCode::kUnavailable));
    }
    throw BadInput("declutter batch: " + abort_message);
  }
  if (g_stop_signal != 0) {
    std::fprintf(stderr, "\nbatch: %s: stopped by signal %d; %zu episode(s) without a result (run the batch again to complete them)\n",
                 options.out.c_str(), static_cast<int>(g_stop_signal), pending.size() - written);
    std::printf("%s", FormatSummary(summary).c_str());
    std::fflush(stdout);
    std::exit(128 + static_cast<int>(g_stop_signal));
  }
  return summary;
}

namespace {

int RunBatch(const std::vector<std::string>& tokens) {
  std::vector<OptionSpec> spec = {{"count"}, {"objects"}, {"seed"}, {"out"}, {"jobs"}, {"shard"}, {"episode-timeout"},
                                  {"retry-failed", false}};
  for (const auto& o : RunOptionsForwarded()) spec.push_back({o.name, o.takes_value});
  Args args(tokens, spec, "batch");
  args.RequirePositional(0, "no positional arguments");
  if (!args.Has("count")) throw BadInput("declutter batch: missing required option --count (see 'declutter batch --help')");
  BatchOptions o;
  o.count = static_cast<int>(args.IntInRange("count", 1, 1, 100000));
  std::tie(o.objects_min, o.objects_max) = args.Range("objects", {3, 10});
  if (o.objects_min < 1 || o.objects_max > 20 || o.objects_min > o.objects_max)
    throw BadInput("declutter batch: --objects must be A..B with 1 <= A <= B <= 20");
  o.seed = args.Seed("seed", 0);
  o.out = args.RequiredStr("out");
  o.jobs = static_cast<int>(args.IntInRange("jobs", 1, 1, 64));
  o.episode_timeout_s = args.Double("episode-timeout", 900.0);
  if (!(o.episode_timeout_s > 0)) throw BadInput("declutter batch: --episode-timeout must be > 0 seconds");
  o.retry_failed = args.Has("retry-failed");
  if (args.Has("shard")) {
    const std::string s = args.Str("shard", "");
    char rest = 0;
    if (std::sscanf(s.c_str(), "%d/%d%c", &o.shard, &o.shards, &rest) != 2 || o.shards < 1 || o.shard < 0 ||
        o.shard >= o.shards)
      throw BadInput("declutter batch: --shard expects I/N with 0 <= I < N, got '" + s + "'");
  }
  for (const auto& opt : RunOptionsForwarded()) {
    if (!args.Has(opt.name)) continue;
    o.run_options.push_back("--" + opt.name);
    if (opt.takes_value) o.run_options.push_back(args.Str(opt.name, ""));
  }
  if (const std::string missing = MissingPlannerMessage(args.Str("planner", "builtin"), args.Str("fast-downward", ""));
      !missing.empty()) {
    std::fprintf(stderr, "declutter batch: --planner fast-downward: %s\n", missing.c_str());
    return static_cast<int>(ExitCode::kUnavailable);
  }
  const BatchSummary summary = RunEpisodesBatch(o);
  std::printf("%s", FormatSummary(summary).c_str());
  return summary.crashed > 0 ? static_cast<int>(ExitCode::kInternalError) : 0;
}

// The paired comparison of two arms (`merge --compare A B`).
int RunCompare(const std::string& a_dir, const std::string& b_dir) {
  const BatchDir a = LoadBatchDir(a_dir), b = LoadBatchDir(b_dir);
  for (const BatchDir* d : {&a, &b}) CheckNoDuplicates({*d});
  std::printf("%s", FormatComparison(a, b).c_str());
  return 0;
}

int RunMerge(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"out"}, {"compare", false}}, "merge");
  if (args.Has("compare")) {
    if (args.positional().size() != 2 || args.Has("out"))
      throw BadInput("declutter merge --compare expects exactly two batch directories A B (and no --out)");
    return RunCompare(args.positional()[0], args.positional()[1]);
  }
  if (args.positional().empty()) throw BadInput("declutter merge: expected one or more batch directories");
  std::vector<BatchDir> dirs;
  for (const auto& dir : args.positional()) dirs.push_back(LoadBatchDir(dir));
  const MergeResult merged = MergeBatchDirs(dirs);  // BadInput on duplicates or different configurations
  for (const auto& note : merged.notes) std::fprintf(stderr, "merge: note: %s\n", note.c_str());
  BatchSummary summary;
  for (const auto& line : merged.lines) AddEpisode(line, &summary);
  std::printf("%s", FormatSummary(summary).c_str());
  for (const auto& m : merged.missing) std::printf("%s\n", m.c_str());
  if (args.Has("out")) {
    const std::string out = args.Str("out", "");
    MakeDirectories(out);
    std::string text;
    for (const auto& line : merged.lines) text += line.dump() + "\n";  // interrupted ones too: every started episode
    WriteTextFile(out + "/results.jsonl", text);
    WriteTextFile(out + "/batch.json", merged.batch.dump(2) + "\n");
    nlohmann::json s = SummaryJson(summary);
    s["config_hash"] = merged.batch.value("config_hash", std::string());
    s["missing_seeds"] = merged.missing_seeds;
    WriteTextFile(out + "/summary.json", s.dump(2) + "\n");
  }
  return merged.missing_seeds.empty() ? 0 : static_cast<int>(ExitCode::kMismatch);
}

const bool kBatch = RegisterCommand({"batch", "run many seeded random episodes (parallel, shardable, resumable)", kBatchHelp, &RunBatch});
const bool kMerge = RegisterCommand({"merge", "combine batch/shard results into one summary; compare two arms", kMergeHelp, &RunMerge});

}  // namespace
}  // namespace declutter::tools
