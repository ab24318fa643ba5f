#include "core/render/display.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/base/error.hpp"

namespace hemo::render {

namespace {
pid_t xvfbPid = -1;

void stopXvfb() {
  if (xvfbPid > 0) {
    kill(xvfbPid, SIGTERM);
    waitpid(xvfbPid, nullptr, 0);
    xvfbPid = -1;
  }
}

bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

std::string findXvfb() {
  for (const char* dir : {"/usr/bin/", "/usr/local/bin/", "/bin/"})
    if (exists(std::string(dir) + "Xvfb")) return std::string(dir) + "Xvfb";
  return "";
}
}  // namespace

void ensureDisplay() {
  const char* display = std::getenv("DISPLAY");
  if (display && *display) return;
  if (xvfbPid > 0) return;
  const std::string xvfb = findXvfb();
  if (xvfb.empty())
    fail("rendering needs a display: DISPLAY is not set and Xvfb is not installed "
         "(apt-get install xvfb, or run under a desktop)");
  // Xvfb picks a free display number itself and writes it to a pipe when it is ready
  // (-displayfd): choosing the number here raced with other processes starting their own Xvfb
  // at the same moment (tests run in parallel), one of them then drawing on the other's server
  // and losing it when that process ended.
  int ready[2];
  if (pipe(ready) != 0) fail("rendering: cannot start Xvfb (pipe failed)");
  std::fflush(nullptr);  // the child must not write out a copy of this process's buffers
  pid_t pid = fork();
  if (pid < 0) {
    close(ready[0]);
    close(ready[1]);
    fail("rendering: cannot start Xvfb (fork failed)");
  }
  if (pid == 0) {
    // the child: quiet, its own process group so a Ctrl-C does not reach it first
    setpgid(0, 0);
    close(ready[0]);
    const int quiet = open("/dev/null", O_WRONLY);
    if (quiet >= 0) {
      dup2(quiet, STDOUT_FILENO);
      dup2(quiet, STDERR_FILENO);
    }
    const std::string fd = std::to_string(ready[1]);
    execl(xvfb.c_str(), "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "2048x2048x24",
          "-nolisten", "tcp", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(ready[1]);
  xvfbPid = pid;
  std::atexit(stopXvfb);
  // the display number, a line on the pipe, within 10 s
  std::string number;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd wait{ready[0], POLLIN, 0};
    if (poll(&wait, 1, 100) <= 0) continue;
    char c;
    if (read(ready[0], &c, 1) != 1 || c == '\n') break;  // the line's end, or Xvfb ended
    number += c;
  }
  close(ready[0]);
  if (!number.empty() && number.find_first_not_of("0123456789") == std::string::npos) {
    setenv("DISPLAY", (":" + number).c_str(), 1);
    return;
  }
  int status = 0;
  if (waitpid(pid, &status, WNOHANG) == pid) {
    xvfbPid = -1;
    fail("rendering: Xvfb exited at once (status ", status, ")");
  }
  stopXvfb();
  fail("rendering: Xvfb did not start within 10 s");
}

}  // namespace hemo::render
