// `declutter batch` and `declutter merge`: many seeded random episodes, in parallel processes, with
// a progress bar, one line per finished episode in results.jsonl, and a summary table.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "common/error.h"
#include "common/json_reader.h"
#include "common/rng.h"
#include "tools/batch_summary.h"
#include "tools/cli.h"
#include "tools/episode_faults.h"
#include "tools/episode_output.h"

extern char** environ;

namespace declutter::tools {
namespace {

constexpr const char* kBatchHelp =
    "usage: declutter batch --count K --objects A..B --seed S --out DIR [--jobs J] [--shard I/N]\n"
    "                       [--episode-timeout SEC] [run options]\n\n"
    "Runs K seeded random clearing episodes (each a `declutter run --random N --seed S_i` in its own\n"
    "process, so a crash ends one episode, not the batch). Episode i (0-based) uses seed S + i and a\n"
    "number of objects drawn from A..B with that seed. Every finished episode appends one JSON line to\n"
    "DIR/results.jsonl; its record is in DIR/episodes/seed_<S_i>/. At the end the summary table is\n"
    "printed and written to DIR/summary.json.\n\n"
    "options:\n"
    "  --count K              number of episodes (required, 1..100000)\n"
    "  --objects A..B         objects per scene (default 3..10; within 1..20)\n"
    "  --seed S               first seed (default 0)\n"
    "  --out DIR              output directory (required; created)\n"
    "  --jobs J               episodes run in parallel (default 1)\n"
    "  --shard I/N            run only episodes with i % N == I (0 <= I < N), for job arrays\n"
    "                         (e.g. Slurm: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT);\n"
    "                         combine the shards' outputs with `declutter merge`\n"
    "  --episode-timeout SEC  kill an episode's process after SEC wall seconds (default 900)\n"
    "run options passed to every episode: --planner, --perception, --push, --config, --too-wide, --images\n\n"
    "example:\n"
    "  declutter batch --count 100 --objects 3..10 --seed 0 --jobs 2 --out batches/b0\n";

constexpr const char* kMergeHelp =
    "usage: declutter merge DIR... [--out DIR]\n\n"
    "Combines the results.jsonl of several batch (or shard) directories into one summary table;\n"
    "with --out, also writes the merged results.jsonl and summary.json there.\n";

struct Job {
  int index = 0;
  std::uint64_t seed = 0;
  int objects = 0;
  std::string dir;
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

pid_t Spawn(const std::vector<std::string>& argv, const std::string& log_path) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("cannot start " + argv[0] + ": " + std::to_string(rc));
  return pid;
}

// The results.jsonl line of a finished episode, from its record (or the way it died).
nlohmann::json ResultLine(const Job& job, int status, bool killed, double wall_s) {
  nlohmann::json line = {{"index", job.index}, {"seed", job.seed}, {"objects", job.objects}, {"dir", job.dir},
                         {"process_wall_time_s", wall_s}};
  if (killed) {
    line["outcome"] = "killed_timeout";
  } else if (WIFSIGNALED(status)) {
    line["outcome"] = "crashed";
    line["signal"] = WTERMSIG(status);
  } else {
    line["exit_code"] = WEXITSTATUS(status);
  }
  const std::string record = job.dir + "/episode.json";
  std::ifstream in(record);
  if (in) {
    try {
      const nlohmann::json j = LoadJsonFile(record);
      if (!line.contains("outcome")) line["outcome"] = j.value("outcome", std::string("unknown"));
      if (j.contains("metrics")) line["metrics"] = j["metrics"];
    } catch (const BadInput&) {
      if (!line.contains("outcome")) line["outcome"] = "unreadable_record";
    }
  } else if (!line.contains("outcome")) {
    line["outcome"] = "no_record";
  }
  ClassifyUnfinishedEpisode(job.dir, &line);  // hardening: write errors, bad input, crashes (episode_faults.h)
  return line;
}

}  // namespace

BatchSummary RunEpisodesBatch(const BatchOptions& options) {
  MakeDirectories(options.out + "/episodes");
  std::vector<Job> pending;
  for (int i = 0; i < options.count; ++i) {
    if (i % options.shards != options.shard) continue;
    Job job;
    job.index = i;
    job.seed = options.seed + static_cast<std::uint64_t>(i);
    Rng rng(job.seed);
    job.objects = static_cast<int>(rng.UniformInt(options.objects_min, options.objects_max));
    job.dir = options.out + "/episodes/seed_" + std::to_string(job.seed);
    pending.push_back(job);
  }
  const std::string exe = SelfExe();
  std::ofstream results(options.out + "/results.jsonl", std::ios::app);
  if (!results) throw Error(options.out + "/results.jsonl: cannot open for writing");

  BatchSummary summary;
  std::map<pid_t, Job> running;
  std::size_t next = 0, done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&](std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  };
  auto finish = [&](const Job& job, int status, bool killed) {
    const nlohmann::json line = ResultLine(job, status, killed, elapsed(job.start));
    results << line.dump() << "\n" << std::flush;
    // hardening: a line that cannot be appended (disk full) stops the batch with what is recorded so
    // far; the episodes still running are stopped (their records stay in their folders).
    if (!results) {
      for (const auto& [pid, running_job] : running) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
      }
      throw OutputError(options.out + "/results.jsonl: cannot append the line of episode seed " +
                                    std::to_string(job.seed) + " (" + (FileSystemFull(options.out) ? "disk full" : "write error") + ")");
    }
    AddEpisode(line, &summary);
    PrintProgress("batch", ++done, pending.size(), elapsed(t0));
  };
  PrintProgress("batch", 0, pending.size(), 0.0);
  while (done < pending.size()) {
    while (running.size() < static_cast<std::size_t>(options.jobs) && next < pending.size()) {
      Job job = pending[next++];
      MakeDirectories(job.dir);
      std::vector<std::string> argv = {exe,      "run", "--random", std::to_string(job.objects), "--seed",
                                       std::to_string(job.seed), "--out", job.dir};
      argv.insert(argv.end(), options.run_options.begin(), options.run_options.end());
      job.start = std::chrono::steady_clock::now();
      job.pid = Spawn(argv, job.dir + "/log.txt");
      running[job.pid] = job;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const Job job = running[pid];
      running.erase(pid);
      finish(job, status, false);
      continue;
    }
    for (auto it = running.begin(); it != running.end();) {
      if (elapsed(it->second.start) > options.episode_timeout_s) {
        kill(it->first, SIGKILL);
        waitpid(it->first, &status, 0);
        finish(it->second, status, true);
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  WriteTextFile(options.out + "/summary.json", SummaryJson(summary).dump(2) + "\n");
  return summary;
}

namespace {

int RunBatch(const std::vector<std::string>& tokens) {
  Args args(tokens,
            {{"count"}, {"objects"}, {"seed"}, {"out"}, {"jobs"}, {"shard"}, {"episode-timeout"}, {"planner"},
             {"perception"}, {"push"}, {"config"}, {"too-wide"}, {"images", false}},
            "batch");
  args.RequirePositional(0, "no positional arguments");
  if (!args.Has("count")) throw BadInput("declutter batch: missing required option --count (see 'declutter batch --help')");
  BatchOptions o;
  o.count = static_cast<int>(args.IntInRange("count", 1, 1, 100000));
  std::tie(o.objects_min, o.objects_max) = args.Range("objects", {3, 10});
  if (o.objects_min < 1 || o.objects_max > 20) throw BadInput("declutter batch: --objects must lie within 1..20");
  o.seed = args.Seed("seed", 0);
  o.out = args.RequiredStr("out");
  o.jobs = static_cast<int>(args.IntInRange("jobs", 1, 1, 64));
  o.episode_timeout_s = args.Double("episode-timeout", 900.0);
  if (args.Has("shard")) {
    const std::string s = args.Str("shard", "");
    if (std::sscanf(s.c_str(), "%d/%d", &o.shard, &o.shards) != 2 || o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
      throw BadInput("declutter batch: --shard expects I/N with 0 <= I < N, got '" + s + "'");
  }
  for (const char* opt : {"planner", "perception", "push", "config", "too-wide"})
    if (args.Has(opt)) o.run_options.insert(o.run_options.end(), {std::string("--") + opt, args.Str(opt, "")});
  if (args.Has("images")) o.run_options.push_back("--images");
  const BatchSummary summary = RunEpisodesBatch(o);
  std::printf("%s", FormatSummary(summary).c_str());
  return summary.crashed > 0 ? static_cast<int>(ExitCode::kInternalError) : 0;
}

int RunMerge(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"out"}}, "merge");
  if (args.positional().empty()) throw BadInput("declutter merge: expected one or more batch directories");
  BatchSummary summary;
  std::string merged;
  for (const auto& dir : args.positional()) {
    const std::string path = dir + "/results.jsonl";
    AddResultsFile(path, &summary);
    merged += ReadTextFile(path);
  }
  std::printf("%s", FormatSummary(summary).c_str());
  if (args.Has("out")) {
    const std::string out = args.Str("out", "");
    MakeDirectories(out);
    WriteTextFile(out + "/results.jsonl", merged);
    WriteTextFile(out + "/summary.json", SummaryJson(summary).dump(2) + "\n");
  }
  return 0;
}

const bool kBatch = RegisterCommand({"batch", "run many seeded random episodes (parallel, shardable)", kBatchHelp, &RunBatch});
const bool kMerge = RegisterCommand({"merge", "combine batch/shard results into one summary", kMergeHelp, &RunMerge});

}  // namespace
}  // namespace declutter::tools
