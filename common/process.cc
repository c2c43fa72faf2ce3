#include "common/process.h"

#include <fcntl.h>
#include <limits.h>
#include <pthread.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <utility>

#include "common/error.h"

extern char** environ;

namespace declutter {
namespace {

std::string ErrnoText(int err) { return std::strerror(err); }

// Opens a redirection file in the parent (so that a failure names the file), close-on-exec.
int OpenFile(const std::string& path, int flags, const char* what) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(std::string("cannot open ") + what + " file '" + path + "': " + ErrnoText(errno));
  return fd;
}

// Closes the file descriptors it holds when it goes out of scope.
struct FdList {
  std::vector<int> fds;
  ~FdList() {
    for (int fd : fds) ::close(fd);
  }
};

std::string Absolute(const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  char cwd[PATH_MAX];
  if (::getcwd(cwd, sizeof cwd) == nullptr) return path;
  return std::string(cwd) + "/" + path;
}

bool IsExecutableFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

}  // namespace

std::string ProcessStatus::Describe() const {
  if (timed_out) return "timed out and was killed";
  if (exited) return "exit status " + std::to_string(exit_code);
  if (signal != 0) {
    const char* name = ::strsignal(signal);
    return "killed by signal " + std::to_string(signal) + (name ? std::string(" (") + name + ")" : std::string());
  }
  return "unknown status";
}

Process::Process(const std::vector<std::string>& argv, const ProcessOptions& options)
    : group_(options.new_process_group) {
  if (argv.empty() || argv[0].empty()) throw Error("Process: empty argv (no program to start)");
  program_ = argv[0];
  std::string program = argv[0];
  if (program.find('/') != std::string::npos) program = Absolute(program);

  FdList parent_fds;  // closed in the parent once the child has them
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  struct Cleanup {
    posix_spawn_file_actions_t* a;
    posix_spawnattr_t* b;
    ~Cleanup() {
      posix_spawn_file_actions_destroy(a);
      posix_spawnattr_destroy(b);
    }
  } cleanup{&actions, &attr};

  if (options.stdin_pipe) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw Error("Process: pipe failed: " + ErrnoText(errno));
    parent_fds.fds.push_back(fds[0]);
    stdin_fd_ = fds[1];
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  } else if (!options.stdin_path.empty()) {
    const int fd = OpenFile(options.stdin_path, O_RDONLY, "stdin");
    parent_fds.fds.push_back(fd);
    posix_spawn_file_actions_adddup2(&actions, fd, STDIN_FILENO);
  }
  if (!options.stdout_path.empty()) {
    const int fd = OpenFile(options.stdout_path, O_WRONLY | O_CREAT | O_TRUNC, "stdout");
    parent_fds.fds.push_back(fd);
    posix_spawn_file_actions_adddup2(&actions, fd, STDOUT_FILENO);
  }
  if (!options.stderr_path.empty()) {
    if (options.stderr_path == options.stdout_path) {
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    } else {
      const int fd = OpenFile(options.stderr_path, O_WRONLY | O_CREAT | O_TRUNC, "stderr");
      parent_fds.fds.push_back(fd);
      posix_spawn_file_actions_adddup2(&actions, fd, STDERR_FILENO);
    }
  }
  if (!options.working_dir.empty()) {
    posix_spawn_file_actions_addchdir_np(&actions, options.working_dir.c_str());
  }

  short flags = POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF;
  sigset_t empty, defaults;
  sigemptyset(&empty);
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGPIPE);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  posix_spawnattr_setsigmask(&attr, &empty);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  if (group_) {
    flags |= POSIX_SPAWN_SETPGROUP;
    posix_spawnattr_setpgroup(&attr, 0);
  }
  posix_spawnattr_setflags(&attr, flags);

  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  args.push_back(const_cast<char*>(program.c_str()));
  for (std::size_t i = 1; i < argv.size(); ++i) args.push_back(const_cast<char*>(argv[i].c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, program.c_str(), &actions, &attr, args.data(), environ);
  if (rc != 0) {
    if (stdin_fd_ >= 0) ::close(stdin_fd_);
    stdin_fd_ = -1;
    std::string why = ErrnoText(rc);
    if (rc == ENOENT) why = options.working_dir.empty() ? "not found" : "not found (or no directory '" + options.working_dir + "')";
    throw Error("cannot start '" + program_ + "': " + why);
  }
  pid_ = pid;
}

Process::~Process() {
  if (pid_ <= 0) return;
  CloseStdin();
  if (!status_) Kill(SIGKILL);
}

Process::Process(Process&& other) noexcept { *this = std::move(other); }

Process& Process::operator=(Process&& other) noexcept {
  if (this != &other) {
    std::swap(pid_, other.pid_);
    std::swap(stdin_fd_, other.stdin_fd_);
    std::swap(group_, other.group_);
    std::swap(program_, other.program_);
    std::swap(status_, other.status_);
  }
  return *this;
}

void Process::WriteStdin(const void* data, std::size_t size) {
  if (stdin_fd_ < 0) throw Error("'" + program_ + "': no stdin pipe to write to");
  // Block SIGPIPE in this thread while writing: a child that has gone away gives EPIPE, not a
  // signal that would end this program. A SIGPIPE raised here is consumed before unblocking.
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  sigset_t pending;
  sigemptyset(&pending);
  sigpending(&pending);
  const bool was_pending = sigismember(&pending, SIGPIPE) == 1;
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  const char* p = static_cast<const char*>(data);
  std::size_t left = size;
  int err = 0;
  while (left > 0) {
    const ssize_t n = ::write(stdin_fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (err == EPIPE && !was_pending) {
    const timespec zero{0, 0};
    while (::sigtimedwait(&pipe_set, nullptr, &zero) < 0 && errno == EINTR) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  if (err != 0) {
    throw Error("'" + program_ + "': writing to its stdin failed: " +
                (err == EPIPE ? std::string("it closed its input (exited?)") : ErrnoText(err)));
  }
}

void Process::CloseStdin() {
  if (stdin_fd_ >= 0) ::close(stdin_fd_);
  stdin_fd_ = -1;
}

void Process::Reap(int raw_status) {
  ProcessStatus s;
  if (WIFEXITED(raw_status)) {
    s.exited = true;
    s.exit_code = WEXITSTATUS(raw_status);
  } else if (WIFSIGNALED(raw_status)) {
    s.signal = WTERMSIG(raw_status);
  }
  status_ = s;
}

std::optional<ProcessStatus> Process::Poll() {
  if (status_ || pid_ <= 0) return status_;
  int raw = 0;
  pid_t w;
  do {
    w = ::waitpid(pid_, &raw, WNOHANG);
  } while (w < 0 && errno == EINTR);
  if (w < 0) throw Error("'" + program_ + "': waitpid failed: " + ErrnoText(errno));
  if (w == pid_) Reap(raw);
  return status_;
}

ProcessStatus Process::Wait() {
  CloseStdin();
  if (status_ || pid_ <= 0) return status_.value_or(ProcessStatus{});
  int raw = 0;
  pid_t w;
  do {
    w = ::waitpid(pid_, &raw, 0);
  } while (w < 0 && errno == EINTR);
  if (w < 0) throw Error("'" + program_ + "': waitpid failed: " + ErrnoText(errno));
  Reap(raw);
  return *status_;
}

ProcessStatus Process::Wait(double timeout_s) {
  CloseStdin();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
  // Poll with a sleep that grows from 1 ms to 20 ms: short runs return quickly, long ones cost little.
  auto sleep = std::chrono::milliseconds(1);
  while (!Poll()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      Kill(SIGKILL);
      ProcessStatus s = status_.value_or(ProcessStatus{});
      s.timed_out = true;
      status_ = s;
      return s;
    }
    std::this_thread::sleep_for(sleep);
    sleep = std::min(sleep * 2, std::chrono::milliseconds(20));
  }
  return *status_;
}

void Process::Kill(int signal) {
  if (pid_ <= 0 || status_) return;
  ::kill(group_ ? -pid_ : pid_, signal);
  if (signal == SIGKILL) {
    int raw = 0;
    pid_t w;
    do {
      w = ::waitpid(pid_, &raw, 0);
    } while (w < 0 && errno == EINTR);
    if (w == pid_) Reap(raw);
  }
}

ProcessStatus RunProcess(const std::vector<std::string>& argv, const ProcessOptions& options, double timeout_s) {
  Process p(argv, options);
  return p.Wait(timeout_s);
}

std::optional<std::string> FindProgram(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    if (IsExecutableFile(name)) return name;
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (IsExecutableFile(candidate)) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

}  // namespace declutter
