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
#include "sim/scene_io.h"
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
    "                       [--episode-timeout SEC] [--retry-failed] [run options]\n"
    "       declutter batch --scenes SCENE_DIR [--count K] --seed S --out DIR [same options]\n\n"
    "Runs K seeded random clearing episodes (each a `declutter run --random N --seed S_i` in its own\n"
    "process, so a crash ends one episode, not the batch). Episode i (0-based) uses seed S + i and a\n"
    "number of objects drawn from A..B with that seed. Every episode adds one JSON line to\n"
    "DIR/results.jsonl; its record is in DIR/episodes/seed_<S_i>/. DIR/batch.json holds the batch's\n"
    "configuration and its hash. At the end the summary table (rates with 95% intervals) is printed\n"
    "and written to DIR/summary.json.\n\n"
    "With --scenes SCENE_DIR the episodes run scene files instead: SCENE_DIR's *.json files sorted by\n"
    "name (not *.expect.json, the regression goldens), episode i the i-th file (`declutter run --scene\n"
    "FILE --seed S_i`; --count K: only the first K). The files' contents go into the configuration hash.\n"
    "A file the scene loader refuses is that episode's bad input: its line has outcome bad_input and\n"
    "the loader's message, no process runs, and the batch goes on.\n\n"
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
    "  --scenes SCENE_DIR     run SCENE_DIR's scene files (see above) instead of random scenes\n"
    "run options passed to every episode (see `declutter run --help`): --planner, --search,\n"
    "  --fast-downward (--planner fast-downward where no Fast Downward is found: exit 6 before any\n"
    "  episode starts),\n"
    "  --perception, --push, --max-actions, --noise, --config / --executor-config FILE,\n"
    "  --kinect-config FILE, --generator-config FILE, --too-wide, --object-set, --images, --video.\n"
    "  Their values (and the config files' contents, validated before the first episode) make the\n"
    "  configuration hash; --images and --video do not change results and are left out of it.\n\n"
    "exit codes: 0 every episode finished (any outcome); 1 some episode crashed or was killed;\n"
    "            2 bad input (also: an episode rejected the run options, or only bad-input\n"
    "            episodes did not finish: scene files refused; DIR holds another\n"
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
  std::string scene;        // batch --scenes: the scene file
  std::string scene_error;  // batch --scenes: why the scene file was refused (then no process runs)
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
  if (!job.scene.empty()) line["scene"] = job.scene;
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

double SecondsSince(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The batch's record of itself (DIR/batch.json): checked against an earlier run's in the same
// directory (a different configuration is refused), then written. Returns its path.
std::string WriteBatchJson(const BatchOptions& options, const nlohmann::json& config, const std::string& config_hash) {
  nlohmann::json batch = {{"format", kBatchFormat},
                          {"config", config},
                          {"config_hash", config_hash},
                          {"objects", options.scenes.empty() ? nlohmann::json{options.objects_min, options.objects_max}
                                                             : nlohmann::json()},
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
  return batch_path;
}

// What results.jsonl already records: one line per seed (a torn last line, from a batch killed while
// writing it, is dropped: its episode runs again).
struct RecordedLines {
  std::size_t num_read = 0;                           // lines read (the torn tail excluded)
  std::vector<nlohmann::json> kept;                   // the latest line of each seed, in first-seen order
  std::map<std::uint64_t, std::size_t> line_of_seed;  // seed -> index into kept
  std::vector<nlohmann::json> replaced;               // older builds' duplicates
};

RecordedLines ReadRecordedLines(const std::string& results_path) {
  RecordedLines r;
  std::vector<nlohmann::json> lines = ReadResultsLines(results_path, /*tolerate_torn_tail=*/true);
  r.num_read = lines.size();
  for (auto& line : lines) {
    const std::uint64_t seed = line.value("seed", std::uint64_t{0});
    auto it = r.line_of_seed.find(seed);
    if (it != r.line_of_seed.end()) {  // an older build's duplicate: keep the latest line
      r.replaced.push_back(r.kept[it->second]);
      r.kept[it->second] = line;
    } else {
      r.line_of_seed[seed] = r.kept.size();
      r.kept.push_back(line);
    }
  }
  return r;
}

// This shard's episodes still to run: those without a line, and (with --retry-failed) those whose
// line is not a finished episode.
struct PendingJobs {
  std::vector<Job> jobs;
  int already_finished = 0, failed_kept = 0, retried = 0;
  std::set<std::uint64_t> rerun;  // seeds with a line that run again
};

PendingJobs FindPendingJobs(const BatchOptions& options, const RecordedLines& recorded) {
  PendingJobs p;
  for (int i = 0; i < options.count; ++i) {
    if (i % options.shards != options.shard) continue;
    Job job;
    job.index = i;
    job.seed = options.seed + static_cast<std::uint64_t>(i);
    if (options.scenes.empty()) {
      job.objects = ObjectsForSeed(job.seed, options.objects_min, options.objects_max);
    } else {
      // Read here with the loader `run --scene` uses: a file it refuses is that episode's bad input,
      // recorded as such, and the batch goes on.
      job.scene = options.scenes.at(static_cast<std::size_t>(i));
      try {
        job.objects = static_cast<int>(sim::LoadScene(job.scene).objects.size());
      } catch (const BadInput& e) {
        job.scene_error = e.what();
      }
    }
    job.dir = "episodes/seed_" + std::to_string(job.seed);
    auto it = recorded.line_of_seed.find(job.seed);
    if (it != recorded.line_of_seed.end()) {
      if (TallyLine(recorded.kept[it->second]).finished) {
        ++p.already_finished;
        continue;
      }
      if (!options.retry_failed) {
        ++p.failed_kept;
        continue;
      }
      ++p.retried;
      p.rerun.insert(job.seed);
    }
    p.jobs.push_back(job);
  }
  return p;
}

// Rewrites results.jsonl without the lines of the episodes that run again (and without a torn tail,
// or duplicates); those lines are appended to results.replaced.jsonl. Nothing to do if there are none.
void RewriteResults(const BatchOptions& options, const std::string& results_path, const PendingJobs& pending,
                    RecordedLines* recorded) {
  const bool torn = recorded->num_read != CountNonEmptyLines(results_path);
  if (pending.rerun.empty() && recorded->replaced.empty() && !torn) return;
  std::string text;
  for (const auto& line : recorded->kept) {
    if (pending.rerun.count(line.value("seed", std::uint64_t{0}))) {
      recorded->replaced.push_back(line);
    } else {
      text += line.dump() + "\n";
    }
  }
  if (!recorded->replaced.empty()) {
    std::ofstream history(options.out + "/results.replaced.jsonl", std::ios::app);
    for (const auto& line : recorded->replaced) history << line.dump() << "\n";
    if (!history) throw Error(options.out + "/results.replaced.jsonl: cannot write");
  }
  WriteTextFile(results_path, text);
}

// Runs the pending episodes, options.jobs at a time, each as a `declutter run` child process with its
// log in its directory, and appends each ended episode's line to `results`. Stops early on SIGTERM or
// SIGINT (g_stop_signal: the children get SIGTERM, then SIGKILL 5 s later) or when an episode refused
// the run options (abort_message); an episode past episode_timeout_s is killed.
class EpisodeScheduler {
 public:
  EpisodeScheduler(const BatchOptions& options, const std::vector<Job>& pending, std::string exe,
                   std::string results_path, std::string config_hash, std::ofstream* results)
      : options_(options), pending_(pending), exe_(std::move(exe)), results_path_(std::move(results_path)),
        config_hash_(std::move(config_hash)), results_(results) {}

  void Run() {
    t0_ = std::chrono::steady_clock::now();
    PrintProgress("batch", 0, pending_.size(), 0.0);
    while (done_ < next_ || next_ < pending_.size()) {
      const bool stopping = g_stop_signal != 0 || !abort_message.empty();
      if (stopping && running_.empty()) break;
      while (!stopping && running_.size() < static_cast<std::size_t>(options_.jobs) && next_ < pending_.size())
        StartNext();
      if (g_stop_signal != 0) StopRunning();
      if (ReapEnded()) continue;
      if (running_.empty() && next_ >= pending_.size()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  std::vector<std::string> refused_dirs;  // directories of episodes that refused the run options
  std::string abort_message;              // why the batch stopped early ("" if it did not)
  int abort_code = 0;                     // the refusing episode's exit code
  std::size_t written = 0;                // lines appended

 private:
  struct Running {
    Job job;
    Process process;
  };

  // Starts pending_[next_] (a scene file the loader refused gets its line at once, no process).
  void StartNext() {
    Job job = pending_[next_++];
    const std::string dir = options_.out + "/" + job.dir;
    MoveAside(dir);
    MakeDirectories(dir);
    if (!job.scene_error.empty()) {
      WriteTextFile(dir + "/log.txt", job.scene_error + "\n");
      nlohmann::json line = {{"index", job.index}, {"seed", job.seed}, {"objects", 0}, {"dir", job.dir},
                             {"scene", job.scene}, {"config_hash", config_hash_}, {"process_wall_time_s", 0.0},
                             {"outcome", "bad_input"}, {"error", job.scene_error}};
      ++done_;
      Append(job, line);
      return;
    }
    std::vector<std::string> argv = {exe_, "run"};
    if (job.scene.empty()) {
      argv.insert(argv.end(), {"--random", std::to_string(job.objects)});
    } else {
      argv.insert(argv.end(), {"--scene", job.scene});
    }
    argv.insert(argv.end(), {"--seed", std::to_string(job.seed), "--out", dir});
    argv.insert(argv.end(), options_.run_options.begin(), options_.run_options.end());
    job.start = std::chrono::steady_clock::now();
    ProcessOptions io;
    io.stdout_path = dir + "/log.txt";
    io.stderr_path = io.stdout_path;
    Process process(argv, io);
    job.pid = process.pid();
    running_.emplace(job.pid, Running{job, std::move(process)});
  }

  // Stops the episodes: SIGTERM, and SIGKILL for any still running 5 s later.
  void StopRunning() {
    if (!stop_seen_) {
      stop_seen_ = true;
      stop_since_ = std::chrono::steady_clock::now();
      for (auto& [pid, r] : running_) r.process.Kill(SIGTERM);
    } else if (SecondsSince(stop_since_) > 5.0) {
      for (auto& [pid, r] : running_) r.process.Kill(SIGKILL);
    }
  }

  // Finishes the episodes that ended and kills those past their time-out; true if any was reaped.
  bool ReapEnded() {
    bool reaped = false;
    for (auto it = running_.begin(); it != running_.end();) {
      if (const auto status = it->second.process.Poll()) {
        const Job job = it->second.job;
        it = running_.erase(it);
        Finish(job, *status, false);
        reaped = true;
      } else if (SecondsSince(it->second.job.start) > options_.episode_timeout_s) {
        it->second.process.Kill(SIGKILL);  // reaps the child
        const ProcessStatus status = it->second.process.Wait();
        const Job job = it->second.job;
        it = running_.erase(it);
        Finish(job, status, true);
        reaped = true;
      } else {
        ++it;
      }
    }
    return reaped;
  }

  // Appends an ended episode's line to results.jsonl.
  void Append(const Job& job, const nlohmann::json& line) {
    *results_ << line.dump() << "\n" << std::flush;
    // hardening: a line that cannot be appended (disk full) stops the batch with what is recorded so
    // far; the episodes still running are stopped (their records stay in their folders).
    if (!*results_) {
      for (const auto& [pid, running_job] : running_) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
      throw OutputError(results_path_ + ": cannot append the line of episode seed " + std::to_string(job.seed) + " (" +
                        (FileSystemFull(options_.out) ? "disk full" : "write error") + ")");
    }
    ++written;
    PrintProgress("batch", done_, pending_.size(), SecondsSince(t0_));
  }

  void Finish(const Job& job, const ProcessStatus& status, bool killed) {
    ++done_;
    if (!killed && !status.exited && (status.signal == SIGTERM || status.signal == SIGINT || status.signal == SIGHUP)) {
      // Stopped from outside (scancel, Ctrl-C): not a verdict on the episode. No line: it counts as
      // interrupted and runs again on the next run of the batch.
      return;
    }
    if (!killed && status.exited &&
        (status.exit_code == static_cast<int>(ExitCode::kBadInput) ||
         status.exit_code == static_cast<int>(ExitCode::kUnavailable)) &&
        !Exists(options_.out + "/" + job.dir + "/episode.json")) {
      // The episode refused its options before it started: every other episode would too.
      refused_dirs.push_back(options_.out + "/" + job.dir);
      if (abort_message.empty()) {
        abort_code = status.exit_code;
        abort_message = "episode seed " + std::to_string(job.seed) + " (" + options_.out + "/" + job.dir +
                        "/log.txt) refused the run options:\n" + LogTail(options_.out + "/" + job.dir + "/log.txt", 2000);
      }
      return;
    }
    Append(job, ResultLine(job, options_.out, config_hash_, status, killed, SecondsSince(job.start)));
  }

  const BatchOptions& options_;
  const std::vector<Job>& pending_;
  const std::string exe_, results_path_, config_hash_;
  std::ofstream* results_;
  std::map<pid_t, Running> running_;
  std::size_t next_ = 0, done_ = 0;
  std::chrono::steady_clock::time_point t0_, stop_since_;
  bool stop_seen_ = false;
};

// The end of a run: the refused episodes' directories moved aside, the summary of the whole directory
// written; an aborted batch (an episode refused the run options) throws BadInput or exits 6, one
// stopped by a signal prints the summary and exits 128 + the signal.
BatchSummary FinishBatch(const BatchOptions& options, const std::string& config_hash, const std::string& batch_path,
                         const std::string& results_path, const EpisodeScheduler& run, std::size_t num_pending) {
  // Refused episodes ran nothing: their directories move aside (their logs stay, as seed_S.prev_N).
  for (const auto& dir : run.refused_dirs) MoveAside(dir);
  // The summary covers the whole directory: earlier runs' lines and interrupted episodes included.
  const BatchDir loaded = LoadBatchDir(options.out);
  BatchSummary summary;
  for (const auto& line : loaded.lines) AddEpisode(line, &summary);
  nlohmann::json summary_json = SummaryJson(summary);
  summary_json["config_hash"] = config_hash;
  WriteTextFile(options.out + "/summary.json", summary_json.dump(2) + "\n");
  if (!run.abort_message.empty()) {
    // Nothing recorded: the directory is left as if this run had not happened, so that the same
    // --out can be used with corrected options.
    if (CountNonEmptyLines(results_path) == 0) {
      std::remove(batch_path.c_str());
      std::remove((options.out + "/summary.json").c_str());
    }
    if (run.abort_code == static_cast<int>(ExitCode::kUnavailable)) {
      std::fprintf(stderr, "declutter batch: %s\n", run.abort_message.c_str());
      std::exit(static_cast<int>(ExitCode::kUnavailable));
    }
    throw BadInput("declutter batch: " + run.abort_message);
  }
  if (g_stop_signal != 0) {
    std::fprintf(stderr, "\nbatch: %s: stopped by signal %d; %zu episode(s) without a result (run the batch again to complete them)\n",
                 options.out.c_str(), static_cast<int>(g_stop_signal), num_pending - run.written);
    std::printf("%s", FormatSummary(summary).c_str());
    std::fflush(stdout);
    std::exit(128 + static_cast<int>(g_stop_signal));
  }
  return summary;
}

}  // namespace

BatchSummary RunEpisodesBatch(const BatchOptions& options) {
  if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards)
    throw BadInput("declutter batch: bad shard " + std::to_string(options.shard) + "/" + std::to_string(options.shards));
  MakeDirectories(options.out + "/episodes");
  const DirLock lock(options.out);
  const nlohmann::json config = BatchConfig(options);
  const std::string config_hash = HashHex(config.dump());
  const std::string batch_path = WriteBatchJson(options, config, config_hash);

  const std::string results_path = options.out + "/results.jsonl";
  RecordedLines recorded = ReadRecordedLines(results_path);
  const PendingJobs pending = FindPendingJobs(options, recorded);
  RewriteResults(options, results_path, pending, &recorded);
  if (pending.already_finished + pending.failed_kept > 0)
    std::fprintf(stderr,
                 "batch: %s: resuming: %d episode(s) already finished, %d failed one(s) kept%s, %d to run\n",
                 options.out.c_str(), pending.already_finished, pending.failed_kept,
                 pending.failed_kept > 0 ? " (--retry-failed re-runs them)" : "", static_cast<int>(pending.jobs.size()));
  if (pending.retried > 0)
    std::fprintf(stderr, "batch: %s: re-running %d failed episode(s)\n", options.out.c_str(), pending.retried);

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

  EpisodeScheduler run(options, pending.jobs, exe, results_path, config_hash, &results);
  run.Run();
  results.close();
  sigaction(SIGTERM, &old_term, nullptr);
  sigaction(SIGINT, &old_int, nullptr);
  return FinishBatch(options, config_hash, batch_path, results_path, run, pending.jobs.size());
}

namespace {

int RunBatch(const std::vector<std::string>& tokens) {
  std::vector<OptionSpec> spec = {{"count"}, {"objects"}, {"seed"}, {"out"}, {"jobs"}, {"shard"}, {"episode-timeout"},
                                  {"retry-failed", false}, {"scenes"}};
  for (const auto& o : RunOptionsForwarded()) spec.push_back({o.name, o.takes_value});
  Args args(tokens, spec, "batch");
  args.RequirePositional(0, "no positional arguments");
  BatchOptions o;
  if (args.Has("scenes")) {
    if (args.Has("objects")) throw BadInput("declutter batch: --objects makes random scenes; --scenes runs scene files");
    o.scenes = SceneFilesIn(args.Str("scenes", ""));
    const long n = static_cast<long>(o.scenes.size());
    o.count = static_cast<int>(args.IntInRange("count", n, 1, n));  // the first K files
    o.scenes.resize(static_cast<std::size_t>(o.count));
  } else {
    if (!args.Has("count"))
      throw BadInput("declutter batch: missing required option --count (see 'declutter batch --help')");
    o.count = static_cast<int>(args.IntInRange("count", 1, 1, 100000));
  }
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
  // Exit 2 when the only episodes that did not finish had bad input (a scene file refused), 1 when
  // any crashed, hung or lost its record.
  const long bad_input = std::count(summary.outcomes.begin(), summary.outcomes.end(), "bad_input");
  if (summary.crashed > bad_input) return static_cast<int>(ExitCode::kInternalError);
  return bad_input > 0 ? static_cast<int>(ExitCode::kBadInput) : 0;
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
