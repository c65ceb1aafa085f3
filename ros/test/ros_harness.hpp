// SPDX-License-Identifier: BSD-3-Clause
// The ROS integration tests' harness: the test process starts roscore and every node itself and
// kills them on every path: RAII on normal and failed-assertion paths, a watchdog thread past a
// deadline, a signal handler, and the test process is a child subreaper so roscore's own children
// (rosmaster, rosout) come back to it.
#pragma once

#include <dirent.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>

namespace gvdtg_test {

using Clock = std::chrono::steady_clock;
inline std::string g_tmp_dir;

// ---- child processes -------------------------------------------------------------------------

constexpr int kMaxPids = 256;
inline std::atomic<pid_t> g_pids[kMaxPids];  // everything we started (and roscore's children), for kill-all

inline void remember(pid_t pid) {
  for (auto& slot : g_pids) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, pid)) return;
  }
}

/// Direct children of `parent` (from /proc).
inline std::vector<pid_t> childrenOf(pid_t parent) {
  std::vector<pid_t> out;
  DIR* dir = opendir("/proc");
  if (!dir) return out;
  while (dirent* e = readdir(dir)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::ifstream stat("/proc/" + std::string(e->d_name) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(pid);
  }
  closedir(dir);
  return out;
}

inline void rememberDescendants(pid_t root) {
  for (pid_t c : childrenOf(root)) {
    remember(c);
    rememberDescendants(c);
  }
}

/// Async-signal-tolerant last resort: SIGKILL everything we know of.
inline void killAllNow() {
  for (auto& slot : g_pids) {
    const pid_t pid = slot.load();
    if (pid > 0) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
    }
  }
}

inline void reapAll() {
  for (pid_t c : childrenOf(getpid())) {
    kill(c, SIGKILL);
    waitpid(c, nullptr, 0);
  }
}

inline void onFatalSignal(int sig) {
  killAllNow();
  signal(sig, SIG_DFL);
  raise(sig);
}

class Process {
 public:
  Process(std::vector<std::string> argv, const std::string& log_name) : log_(g_tmp_dir + "/" + log_name) {
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      // Before exec the child still has the test's handlers, and a signal there (a stop() right
      // after the start) would run killAllNow() on the test's processes, roscore included.
      for (int sig : {SIGINT, SIGTERM, SIGABRT, SIGSEGV, SIGHUP}) signal(sig, SIG_DFL);
      setpgid(0, 0);
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
      }
      execv(args[0], args.data());
      _exit(127);
    }
    remember(pid_);
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() { stop(); }

  bool running() {
    if (exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      status_ = status;
      return false;
    }
    return true;
  }
  /// Exit code, or -1 when it did not exit within `timeout_s` (or died by a signal: 128 + sig).
  int waitExit(double timeout_s) {
    const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (running() && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!exited_) return -1;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : 128 + WTERMSIG(status_);
  }
  /// SIGINT, up to 5 s grace, then SIGKILL of it and of its descendants.
  void stop() {
    if (exited_ || pid_ <= 0) return;
    const std::vector<pid_t> kids = childrenOf(pid_);
    for (pid_t k : kids) remember(k);
    kill(pid_, SIGINT);
    if (waitExit(5.0) < 0) {
      kill(-pid_, SIGKILL);
      kill(pid_, SIGKILL);
      waitExit(2.0);
    }
    for (pid_t k : kids) {
      if (kill(k, 0) == 0) kill(k, SIGKILL);
      waitpid(k, nullptr, WNOHANG);  // they are ours via the subreaper flag
    }
  }
  std::string log() const {
    std::ifstream in(log_);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  pid_t pid() const { return pid_; }

 private:
  std::string log_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

inline int freeLoopbackPort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  socklen_t len = sizeof(addr);
  if (s < 0 || bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
      getsockname(s, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
    std::perror("freeLoopbackPort");
    std::exit(2);
  }
  const int port = ntohs(addr.sin_port);
  ::close(s);
  return port;
}

/// The tests' main: a roscore on a free loopback port with its environment, `before_tests` once
/// the master is up (with an async spinner running), then RUN_ALL_TESTS(), everything bounded by
/// a watchdog of `watchdog_s` seconds; `after_tests` runs before roscore stops (to stop the nodes
/// while their master is still there). Returns the process exit code.
inline int runWithRoscore(int argc, char** argv, const char* roscore_path, int watchdog_s,
                          const std::function<void()>& before_tests, const std::function<void()>& after_tests = {}) {
  ::testing::InitGoogleTest(&argc, argv);
  prctl(PR_SET_CHILD_SUBREAPER, 1);
  for (int sig : {SIGINT, SIGTERM, SIGABRT, SIGSEGV, SIGHUP}) signal(sig, onFatalSignal);

  char tmpl[] = "/tmp/gvdtg_ros_test_XXXXXX";
  if (!mkdtemp(tmpl)) return 2;
  g_tmp_dir = tmpl;
  const int port = freeLoopbackPort();
  const std::string uri = "http://127.0.0.1:" + std::to_string(port);
  setenv("ROS_MASTER_URI", uri.c_str(), 1);
  setenv("ROS_HOSTNAME", "127.0.0.1", 1);
  setenv("ROS_IP", "127.0.0.1", 1);
  setenv("ROS_HOME", g_tmp_dir.c_str(), 1);
  setenv("ROS_LOG_DIR", (g_tmp_dir + "/log").c_str(), 1);
  setenv("ROSCONSOLE_STDOUT_LINE_BUFFERED", "1", 1);
  std::printf("roscore at %s, logs in %s\n", uri.c_str(), g_tmp_dir.c_str());

  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    const auto end = Clock::now() + std::chrono::seconds(watchdog_s);
    while (!finished && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!finished) {
      std::fprintf(stderr, "watchdog: test exceeded %d s; killing every child\n", watchdog_s);
      killAllNow();
      reapAll();
      _exit(3);
    }
  });

  int rc = 1;
  {
    Process roscore({roscore_path, "-p", std::to_string(port)}, "roscore.log");
    ros::init(argc, argv, "gvdtg_test", ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
    const auto end = Clock::now() + std::chrono::seconds(30);
    while (!ros::master::check() && Clock::now() < end && roscore.running())
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!ros::master::check()) {
      std::fprintf(stderr, "roscore did not come up on %s:\n%s\n", uri.c_str(), roscore.log().c_str());
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      rememberDescendants(roscore.pid());
      ros::AsyncSpinner spinner(2);
      spinner.start();
      if (before_tests) before_tests();
      rc = RUN_ALL_TESTS();
      if (after_tests) after_tests();
      spinner.stop();
      ros::shutdown();
    }
  }  // roscore stopped here
  reapAll();
  finished = true;
  watchdog.join();
  if (rc == 0) std::system(("rm -rf " + g_tmp_dir).c_str());
  return rc;
}

}  // namespace gvdtg_test
