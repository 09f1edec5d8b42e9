// SPDX-License-Identifier: BSD-3-Clause
#include "scanfeat/visualization/display.h"

#include <X11/Xlib.h>
#undef Status  // Xlib's macro would hide scanfeat::Status
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

namespace scanfeat {

namespace {

pid_t g_xvfb = 0;

void stopXvfb() {
  if (g_xvfb > 0) {
    kill(g_xvfb, SIGTERM);
    waitpid(g_xvfb, nullptr, 0);
    g_xvfb = 0;
  }
}

bool reachable(const char* name) {
  if (!name || !*name) return false;
  Display* d = XOpenDisplay(name);
  if (!d) return false;
  XCloseDisplay(d);
  return true;
}

bool onPath(const char* program) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "/usr/bin:/bin";
  std::size_t b = 0;
  while (b <= p.size()) {
    std::size_t e = p.find(':', b);
    if (e == std::string::npos) e = p.size();
    const std::string f = p.substr(b, e - b) + "/" + program;
    if (access(f.c_str(), X_OK) == 0) return true;
    b = e + 1;
  }
  return false;
}

// Start Xvfb on a display it chooses itself (-displayfd), so that concurrent runs never race
// for a display number; it dies with this process (PR_SET_PDEATHSIG, atexit).
Status startXvfb() {
  if (!onPath("Xvfb"))
    return Status::error(
        StatusCode::io_error,
        "no X display for off-screen rendering: DISPLAY is not set or not reachable, and Xvfb is "
        "not installed (apt-get install xvfb libgl1-mesa-dri, or run under xvfb-run)");
  int fds[2];
  if (pipe(fds) != 0)
    return Status::error(StatusCode::io_error, std::string("pipe: ") + std::strerror(errno));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0)
    return Status::error(StatusCode::io_error, std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    close(fds[0]);
    const int null = open("/dev/null", O_RDWR);
    if (null >= 0) {
      dup2(null, 0);
      dup2(null, 1);
      dup2(null, 2);
    }
    const std::string fd = std::to_string(fds[1]);
    execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", "2048x2048x24", "-nolisten",
           "tcp", "-noreset", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(fds[1]);
  // Xvfb writes the display number when it accepts connections.
  std::string num;
  pollfd pfd{fds[0], POLLIN, 0};
  for (int waited = 0; waited < 20000;) {
    const int r = poll(&pfd, 1, 200);
    waited += 200;
    if (r > 0) {
      char buf[16];
      const ssize_t n = read(fds[0], buf, sizeof buf);
      if (n <= 0) break;
      num.append(buf, static_cast<std::size_t>(n));
      if (num.find('\n') != std::string::npos) break;
    }
    if (waitpid(pid, nullptr, WNOHANG) == pid) break;
  }
  close(fds[0]);
  while (!num.empty() && (num.back() == '\n' || num.back() == ' ')) num.pop_back();
  if (num.empty()) {
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
    return Status::error(StatusCode::io_error,
                         "Xvfb did not start (is it installed and working? try xvfb-run)");
  }
  g_xvfb = pid;
  std::atexit(stopXvfb);
  const std::string name = ":" + num;
  setenv("DISPLAY", name.c_str(), 1);
  if (!reachable(name.c_str()))
    return Status::error(StatusCode::io_error,
                         "started Xvfb on " + name + " but cannot connect to it");
  return Status::success();
}

}  // namespace

Status ensureDisplay() {
  static std::mutex m;
  static bool ok = false;
  std::lock_guard<std::mutex> lock(m);
  if (ok) return Status::success();
  if (reachable(std::getenv("DISPLAY"))) {
    ok = true;
    return Status::success();
  }
  Status s = startXvfb();
  ok = s.ok();
  return s;
}

}  // namespace scanfeat
