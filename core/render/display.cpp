#include "core/render/display.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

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
  // a free display number: no lock file and no socket
  int number = -1;
  for (int n = 90 + (getpid() % 50); n < 400; ++n)
    if (!exists("/tmp/.X" + std::to_string(n) + "-lock") &&
        !exists("/tmp/.X11-unix/X" + std::to_string(n))) {
      number = n;
      break;
    }
  if (number < 0) fail("rendering: no free X display number for Xvfb");
  const std::string name = ":" + std::to_string(number);
  pid_t pid = fork();
  if (pid < 0) fail("rendering: cannot start Xvfb (fork failed)");
  if (pid == 0) {
    // the child: quiet, its own process group so a Ctrl-C does not reach it first
    setpgid(0, 0);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(xvfb.c_str(), "Xvfb", name.c_str(), "-screen", "0", "2048x2048x24", "-nolisten", "tcp",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  xvfbPid = pid;
  std::atexit(stopXvfb);
  const std::string socket = "/tmp/.X11-unix/X" + std::to_string(number);
  for (int k = 0; k < 100; ++k) {
    if (exists(socket)) {
      setenv("DISPLAY", name.c_str(), 1);
      return;
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      xvfbPid = -1;
      fail("rendering: Xvfb exited at once (status ", status, ")");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  stopXvfb();
  fail("rendering: Xvfb did not start within 5 s");
}

}  // namespace hemo::render
