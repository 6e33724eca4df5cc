#include "run/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace mapunc::run {
namespace {

ExitStatus FromWaitStatus(int ws) {
  ExitStatus s;
  if (WIFEXITED(ws)) {
    s.exited = true;
    s.code = WEXITSTATUS(ws);
  } else if (WIFSIGNALED(ws)) {
    s.signal = WTERMSIG(ws);
  }
  return s;
}

}  // namespace

std::string ExitStatus::Describe() const {
  if (exited) return "exit " + std::to_string(code);
  const char* n = ::strsignal(signal);
  return std::string("killed by signal ") + std::to_string(signal) +
         (n ? std::string(" (") + n + ")" : "");
}

ChildProcess::ChildProcess(std::string name, const std::vector<std::string>& argv,
                           const std::string& log_path, const std::vector<std::string>& extra_env)
    : name_(std::move(name)) {
  if (argv.empty()) throw std::runtime_error(name_ + ": empty command line");
  if (::access(argv[0].c_str(), X_OK) != 0)
    throw std::runtime_error(name_ + ": " + argv[0] + " is not an executable (build it first)");
  // Everything the child needs is prepared before fork (no allocation after it).
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  // The environment: ours, with extra_env entries replacing same-named ones.
  std::vector<std::string> env_strings;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    const std::string key = entry.substr(0, entry.find('='));
    bool overridden = false;
    for (const auto& x : extra_env) overridden |= x.compare(0, key.size() + 1, key + "=") == 0;
    if (!overridden) env_strings.push_back(entry);
  }
  env_strings.insert(env_strings.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> cenv;
  for (auto& e : env_strings) cenv.push_back(const_cast<char*>(e.c_str()));
  cenv.push_back(nullptr);
  int log_fd = -1;
  if (!log_path.empty()) {
    log_fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log_fd < 0)
      throw std::runtime_error(name_ + ": cannot open log " + log_path + ": " +
                               std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    if (log_fd >= 0) ::close(log_fd);
    throw std::runtime_error(name_ + ": fork failed: " + std::strerror(errno));
  }
  if (pid_ == 0) {
    // Child: die with the parent, even if it is SIGKILLed.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    // Default signal dispositions and an empty mask for the new program.
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    if (log_fd >= 0) {
      ::dup2(log_fd, STDOUT_FILENO);
      ::dup2(log_fd, STDERR_FILENO);
    }
    ::execve(cargv[0], cargv.data(), cenv.data());
    ::_exit(127);
  }
  if (log_fd >= 0) ::close(log_fd);
}

ChildProcess::~ChildProcess() {
  if (!status_) Stop();
}

bool ChildProcess::Running() {
  if (status_) return false;
  int ws = 0;
  const pid_t r = ::waitpid(pid_, &ws, WNOHANG);
  if (r == pid_) {
    status_ = FromWaitStatus(ws);
    return false;
  }
  return true;
}

std::optional<ExitStatus> ChildProcess::WaitFor(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (Running()) {
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return status_;
}

void ChildProcess::Signal(int sig) {
  if (!status_ && pid_ > 0) ::kill(pid_, sig);
}

ExitStatus ChildProcess::Stop(std::chrono::milliseconds timeout, bool* killed) {
  if (killed) *killed = false;
  if (status_) return *status_;
  Signal(SIGTERM);
  if (auto s = WaitFor(timeout)) return *s;
  Signal(SIGKILL);
  if (killed) *killed = true;
  int ws = 0;
  while (::waitpid(pid_, &ws, 0) < 0 && errno == EINTR) {
  }
  status_ = FromWaitStatus(ws);
  return *status_;
}

}  // namespace mapunc::run
