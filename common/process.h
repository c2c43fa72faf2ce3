#pragma once
/// @file
/// The project's one way to start another program: an argv vector, never a shell (so no quoting, and
/// a `'` or a space in a path is just a character), optional redirection of the child's stdin, stdout
/// and stderr to files (or stdin from a pipe the parent writes), waiting with a time-out, killing, and
/// the exit status or signal as a value.
///
///     declutter::Process p({"ffmpeg", "-y", "-i", in, out}, {.stderr_path = dir + "/ffmpeg.log"});
///     const declutter::ProcessStatus s = p.Wait(30.0);   // kills the child if it runs longer
///     if (!s.Succeeded()) throw Error("ffmpeg: " + s.Describe());
///
/// Children are started with `posix_spawn` (safe in a threaded program), with the default
/// disposition of SIGPIPE and an empty signal mask. A `Process` that is destroyed while its child
/// still runs kills the child (SIGKILL) and reaps it: no child outlives its handle unnoticed.

#include <sys/types.h>

#include <csignal>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace declutter {

/// How to start a child. Empty paths inherit the parent's stream.
struct ProcessOptions {
  /// The child's stdin is read from this file (empty: inherited). Ignored when `stdin_pipe` is set.
  std::string stdin_path;
  /// The child's stdin is a pipe that the parent writes with `Process::WriteStdin` and ends with
  /// `Process::CloseStdin` (or `Wait`).
  bool stdin_pipe = false;
  /// The child's stdout goes to this file, created or truncated (empty: inherited).
  std::string stdout_path;
  /// The child's stderr goes to this file (empty: inherited). The same path as `stdout_path` sends
  /// both streams into one file, in order.
  std::string stderr_path;
  /// The child's working directory (empty: the parent's).
  std::string working_dir;
  /// The child leads a new process group, and `Kill` signals the whole group (for programs that
  /// start their own children, such as driver scripts).
  bool new_process_group = false;
};

/// How a child ended (or that it was killed for running too long).
struct ProcessStatus {
  /// True when the child called exit; `exit_code` is then its status.
  bool exited = false;
  /// The exit status when `exited`, else -1.
  int exit_code = -1;
  /// The signal that ended the child when it did not exit, else 0.
  int signal = 0;
  /// True when `Wait(timeout_s)` killed the child because it ran past the time-out.
  bool timed_out = false;

  /// Exited with status 0.
  bool Succeeded() const { return exited && exit_code == 0; }
  /// "exit status 1", "killed by signal 9 (Killed)", "timed out after the limit and was killed".
  std::string Describe() const;
};

/// A started child process. Move-only.
class Process {
 public:
  /// Starts `argv[0]` with the arguments `argv[1..]`. A program name without a '/' is looked up on
  /// PATH; relative paths (program and redirection files) are relative to the parent's working
  /// directory, also with `working_dir`. Throws `Error` when argv is empty, a redirection file cannot be opened, or the program
  /// cannot be executed (not found, not executable); the message names the program and the reason.
  explicit Process(const std::vector<std::string>& argv, const ProcessOptions& options = {});
  /// Kills (SIGKILL) and reaps the child if it has not been waited for.
  ~Process();
  Process(Process&& other) noexcept;
  Process& operator=(Process&& other) noexcept;
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  /// The child's process id.
  pid_t pid() const { return pid_; }
  /// Whether the child has been reaped (by `Poll`, `Wait` or `Kill`).
  bool finished() const { return status_.has_value(); }

  /// Writes `size` bytes to the child's stdin pipe, blocking while the pipe is full. Throws `Error`
  /// when there is no stdin pipe or the child closed it (for example because it exited); never
  /// raises SIGPIPE in the parent.
  void WriteStdin(const void* data, std::size_t size);
  /// Closes the stdin pipe (the child sees end of file). No effect without one.
  void CloseStdin();

  /// The status if the child has ended (reaping it), else nullopt; never blocks.
  std::optional<ProcessStatus> Poll();
  /// Closes the stdin pipe and waits until the child ends.
  ProcessStatus Wait();
  /// Closes the stdin pipe and waits at most `timeout_s` seconds; a child still running then is
  /// killed (SIGKILL) and reaped, and the status has `timed_out` set.
  ProcessStatus Wait(double timeout_s);
  /// Sends `signal` (default SIGKILL) to the child, or to its group with `new_process_group`. No effect
  /// when the child was already reaped. After SIGKILL the child is reaped and its status returned by
  /// later `Poll`/`Wait` calls.
  void Kill(int signal = SIGKILL);

 private:
  void Reap(int raw_status);
  pid_t pid_ = -1;
  int stdin_fd_ = -1;
  bool group_ = false;
  std::string program_;
  std::optional<ProcessStatus> status_;
};

/// Starts `argv` and waits at most `timeout_s` seconds for it (see `Process::Wait(double)`).
ProcessStatus RunProcess(const std::vector<std::string>& argv, const ProcessOptions& options, double timeout_s);

/// The full path of `name` found on PATH (or `name` itself when it contains a '/' and is
/// executable), else nullopt. For "is ffmpeg installed?" checks before starting it.
std::optional<std::string> FindProgram(const std::string& name);

}  // namespace declutter
