#include "core/render/display.hpp"

#include <X11/Xlib.h>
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
Display* connection = nullptr;  // the shared X connection (closed by the system at exit)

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

// Starts Xvfb on display `number`; true once it says it is ready (-displayfd), false when it
// exits at once (the number is taken: another server listens there).
bool startXvfb(const std::string& xvfb, int number) {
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
    const std::string fd = std::to_string(ready[1]), display = ":" + std::to_string(number);
    execl(xvfb.c_str(), "Xvfb", display.c_str(), "-displayfd", fd.c_str(), "-screen", "0",
          "2048x2048x24", "-nolisten", "tcp", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(ready[1]);
  // the display number, a line on the pipe, within 10 s; the pipe closes if Xvfb exits
  std::string said;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd wait{ready[0], POLLIN, 0};
    if (poll(&wait, 1, 100) <= 0) continue;
    char c;
    if (read(ready[0], &c, 1) != 1 || c == '\n') break;  // the line's end, or Xvfb ended
    said += c;
  }
  close(ready[0]);
  if (said == std::to_string(number)) {
    xvfbPid = pid;
    return true;
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  return false;
}
}  // namespace

void ensureDisplay() {
  if (connection) return;
  const char* display = std::getenv("DISPLAY");
  if (!display || !*display) {
    const std::string xvfb = findXvfb();
    if (xvfb.empty())
      fail(
          "rendering needs a display: DISPLAY is not set and Xvfb is not installed "
          "(apt-get install xvfb, or run under a desktop)");
    // A display number of its own: one spread by the process id, the next ones where that is
    // taken. Not Xvfb's own search (-displayfd alone), which probes every lower number and so,
    // while other processes' servers run there, briefly takes their sockets: a picture of
    // theirs connecting at that moment failed ("bad X server connection") and VTK aborted.
    const int first = 100 + static_cast<int>(getpid() % 20000) * 3 % 20000;
    int taken = -1;
    for (int k = 0; k < 40 && taken < 0; ++k)
      if (startXvfb(xvfb, first + k)) taken = first + k;
    if (taken < 0)
      fail("rendering: Xvfb did not start (40 display numbers from ", first, " tried)");
    std::atexit(stopXvfb);
    setenv("DISPLAY", (":" + std::to_string(taken)).c_str(), 1);
  }
  // one connection for every picture, opened now (a server just started may take a moment)
  for (int attempt = 0; attempt < 50 && !connection; ++attempt) {
    connection = XOpenDisplay(nullptr);
    if (!connection) usleep(100000);
  }
  if (!connection)
    fail("rendering: cannot connect to the X display '", std::getenv("DISPLAY"), "'");
}

void* sharedDisplay() {
  ensureDisplay();
  return connection;
}

}  // namespace hemo::render
