#include "cad/ChildAttempts.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>

namespace remesh6d {

namespace {

// The child's first byte says how its attempt ended; the rest is the text.
constexpr char kSucceeded = 'S', kFailed = 'F', kFinal = 'X';

void writeAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<std::size_t>(n);
  }
}

std::string readAll(int fd) {
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return text;
    text.append(buffer, static_cast<std::size_t>(n));
  }
}

[[noreturn]] void runChild(int fd, pid_t parent, double value,
                           const std::function<std::string(double)>& attempt) {
  // The child dies with its parent (a timeout or Ctrl-C that kills remesh6d
  // would otherwise leave Gmsh meshing, and later writing, on its own).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
  // A crash ends the child at once and is the parent's to report, whatever
  // handler the parent installed (a test runner's, for one).
  for (const int crash : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(crash, SIG_DFL);
  char status = kFailed;
  std::string text;
  try {
    text = attempt(value);
    status = kSucceeded;
  } catch (const FinalAttemptFailure& e) {
    status = kFinal;
    text = e.what();
  } catch (const std::exception& e) {
    text = e.what();
  } catch (...) {
    text = "unknown exception";
  }
  writeAll(fd, std::string(1, status) + text);
  ::close(fd);
  std::cout.flush();
  std::cerr.flush();
  // No destructors or atexit handlers: they belong to the parent (its temporary
  // output file, Gmsh's finalization).
  ::_exit(status == kSucceeded ? 0 : 1);
}

}  // namespace

ChildAttempts firstSucceedingChild(const std::vector<double>& values,
                                   const std::function<std::string(double)>& attempt) {
  ChildAttempts out;
  const pid_t parent = ::getpid();
  for (const double value : values) {
    int fds[2];
    if (::pipe(fds) != 0)
      throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
    // Buffered output would otherwise be written twice, once by each process.
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(std::string("cannot start a process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      ::close(fds[0]);
      runChild(fds[1], parent, value, attempt);
    }
    ::close(fds[1]);
    const std::string message = readAll(fds[0]);
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    const char how = message.empty() ? kFailed : message[0];
    const std::string text = message.empty() ? std::string() : message.substr(1);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && how == kSucceeded) {
      out.succeeded = true;
      out.value = value;
      out.result = text;
      return out;
    }
    if (how == kFinal) throw std::runtime_error(text);
    std::string reason = text;
    if (WIFSIGNALED(status))
      reason = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
               strsignal(WTERMSIG(status)) + ")";
    else if (reason.empty())
      reason = "exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    out.failed.push_back({value, reason});
  }
  return out;
}

}  // namespace remesh6d
