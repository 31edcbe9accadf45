#pragma once
// Running the terracast binary as a hostile world would (issue 11): with a file-size limit (a
// full disk without root: writes past the limit fail with EFBIG, SIGXFSZ ignored), or as a
// child process to send real signals to.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace tc::test {

/// The binary under test: $TC_TERRACAST_UNDER_TEST if set (to check a test against another
/// build, e.g. the commit before a fix), else the one built with the tests.
inline std::string terracastBinary() {
  const char* e = std::getenv("TC_TERRACAST_UNDER_TEST");
  return e ? e : TC_TERRACAST;
}

struct Child {
  pid_t pid = -1;
  int errFd = -1, outFd = -1;  ///< read ends of the child's stderr and stdout
};

/// Starts `terracast ARGS...` in `cwd` with RLIMIT_FSIZE = maxFileBytes (0: no limit) and
/// SIGXFSZ ignored, so that writing past the limit fails as on a full disk. stdout and stderr
/// are pipes (a pipe has no file-size limit). stdin is /dev/null.
inline Child spawnTerracast(const std::vector<std::string>& args, const std::string& cwd, rlim_t maxFileBytes = 0) {
  int err[2], out[2];
  if (::pipe(err) != 0 || ::pipe(out) != 0) std::abort();
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(err[1], 2);
    ::dup2(out[1], 1);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, 0);
    ::close(err[0]);
    ::close(out[0]);
    if (maxFileBytes > 0) {
      const struct rlimit lim { maxFileBytes, maxFileBytes };
      ::setrlimit(RLIMIT_FSIZE, &lim);
    }
    ::signal(SIGXFSZ, SIG_IGN);  // survives exec: writes fail with EFBIG instead of killing
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    const std::string bin = terracastBinary();
    std::vector<char*> argv{const_cast<char*>(bin.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(err[1]);
  ::close(out[1]);
  c.errFd = err[0];
  c.outFd = out[0];
  return c;
}

struct Finished {
  int rc = -1;     ///< exit status, or -1 if killed by a signal
  int signal = 0;  ///< the signal that ended it, if any
  std::string err, out;
};

/// Reads the child's stdout and stderr to the end and reaps it.
inline Finished finish(Child& c) {
  Finished f;
  struct pollfd fds[2] = {{c.errFd, POLLIN, 0}, {c.outFd, POLLIN, 0}};
  int open = 2;
  char buf[4096];
  while (open > 0) {
    if (::poll(fds, 2, -1) < 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        (i == 0 ? f.err : f.out).append(buf, size_t(n));
      } else {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  int st = 0;
  ::waitpid(c.pid, &st, 0);
  if (WIFEXITED(st)) f.rc = WEXITSTATUS(st);
  if (WIFSIGNALED(st)) f.signal = WTERMSIG(st);
  return f;
}

/// `terracast ARGS...` in cwd (with a file-size limit if maxFileBytes > 0), to its end.
inline Finished runLimited(const std::vector<std::string>& args, const std::string& cwd, rlim_t maxFileBytes = 0) {
  Child c = spawnTerracast(args, cwd, maxFileBytes);
  return finish(c);
}

/// The names in a directory, sorted (to show that nothing was left behind).
inline std::vector<std::string> namesIn(const std::string& dir) {
  std::vector<std::string> v;
  for (const auto& e : std::filesystem::directory_iterator(dir)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

inline int lineCount(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

}  // namespace tc::test
