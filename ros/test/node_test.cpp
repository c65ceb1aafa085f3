// SPDX-License-Identifier: BSD-3-Clause
// Integration test of gvdtg_explore against a real roscore on a free loopback port. The test
// process starts roscore and every node run itself and kills them on every path: RAII on normal
// and failed-assertion paths, a watchdog thread past a deadline, a signal handler, and the test
// process is a child subreaper so roscore's own children (rosmaster, rosout) come back to it.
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
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include "gvdtg/frontier/grid_frontiers.hpp"
#include "gvdtg/grid/grid_algorithms.hpp"
#include "gvdtg/io/map_io.hpp"
#include "gvdtg_ros/conversions.hpp"

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kWatchdogSeconds = 150;  // the whole binary; ctest's TIMEOUT is larger
std::string g_tmp_dir;

// ---- child processes -------------------------------------------------------------------------

constexpr int kMaxPids = 256;
std::atomic<pid_t> g_pids[kMaxPids];  // everything we started (and roscore's children), for kill-all

void remember(pid_t pid) {
  for (auto& slot : g_pids) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, pid)) return;
  }
}

/// Direct children of `parent` (from /proc).
std::vector<pid_t> childrenOf(pid_t parent) {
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

void rememberDescendants(pid_t root) {
  for (pid_t c : childrenOf(root)) {
    remember(c);
    rememberDescendants(c);
  }
}

/// Async-signal-tolerant last resort: SIGKILL everything we know of.
void killAllNow() {
  for (auto& slot : g_pids) {
    const pid_t pid = slot.load();
    if (pid > 0) {
      kill(-pid, SIGKILL);
      kill(pid, SIGKILL);
    }
  }
}

void reapAll() {
  for (pid_t c : childrenOf(getpid())) {
    kill(c, SIGKILL);
    waitpid(c, nullptr, 0);
  }
}

extern "C" void onFatalSignal(int sig) {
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

int freeLoopbackPort() {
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

// ---- maps ------------------------------------------------------------------------------------

struct TestMaps {
  gvdtg::OccupancyGrid full;     // S1 ground truth (all known)
  gvdtg::OccupancyGrid partial;  // what a first 360° scan of radius 3 m from the start reveals
  gvdtg::Pose2 start;
};

TestMaps makeMaps() {
  const auto loaded = gvdtg::io::loadMap(std::string(GVDTG_SOURCE_DIR) + "/maps/S1.yaml");
  TestMaps m{loaded.grid, loaded.grid, loaded.meta.start.value_or(gvdtg::Pose2{1.525, 1.525, 0.0})};
  const gvdtg::CellIndex s = m.full.worldToCell(m.start.position());
  const double r_cells = 3.0 / m.full.resolution();
  for (int y = 0; y < m.full.height(); ++y) {
    for (int x = 0; x < m.full.width(); ++x) {
      bool seen = std::hypot(x - s.x, y - s.y) <= r_cells;
      if (seen) {  // visible when no occupied cell lies before it on the line from the start
        gvdtg::forEachSupercoverCell(s, {x, y}, [&](int cx, int cy) {
          if (cx == x && cy == y) return false;
          if (m.full.get(cx, cy) != gvdtg::CellState::Free) seen = false;
          return seen;
        });
      }
      if (!seen) m.partial(x, y) = gvdtg::CellState::Unknown;
    }
  }
  return m;
}

nav_msgs::OccupancyGrid toMsg(const gvdtg::OccupancyGrid& g) {
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = "map";
  msg.header.stamp = ros::Time::now();
  msg.info.width = static_cast<unsigned>(g.width());
  msg.info.height = static_cast<unsigned>(g.height());
  msg.info.resolution = static_cast<float>(g.resolution());
  msg.info.origin.position.x = g.origin().x;
  msg.info.origin.position.y = g.origin().y;
  msg.info.origin.orientation.w = 1.0;
  msg.data.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    msg.data[i] = g[i] == gvdtg::CellState::Free ? 0 : g[i] == gvdtg::CellState::Occupied ? 100 : -1;
  }
  return msg;
}

/// The same world in a bigger grid: `pad` unknown cells added on the left and bottom.
gvdtg::OccupancyGrid padded(const gvdtg::OccupancyGrid& g, int pad) {
  gvdtg::OccupancyGrid out(g.width() + pad, g.height() + pad, g.resolution(),
                           {g.origin().x - pad * g.resolution(), g.origin().y - pad * g.resolution()});
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) out(x + pad, y + pad) = g(x, y);
  return out;
}

/// The goal is in a known-free cell and a frontier cell of `map` is within `tol_m` of it.
::testing::AssertionResult goalAtFrontier(const gvdtg::OccupancyGrid& map, double gx, double gy, double tol_m) {
  const gvdtg::CellIndex c = map.worldToCell({gx, gy});
  if (!map.isFree(c.x, c.y))
    return ::testing::AssertionFailure() << "goal (" << gx << ", " << gy << ") is not in a known-free cell";
  const int r = static_cast<int>(std::ceil(tol_m / map.resolution()));
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      if (std::hypot(dx, dy) * map.resolution() <= tol_m && map.inBounds(c.x + dx, c.y + dy) &&
          gvdtg::frontier::isFrontierCell(map, c.x + dx, c.y + dy))
        return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no frontier cell within " << tol_m << " m of the goal (" << gx << ", " << gy
                                       << ")";
}

// ---- the node under test and what it publishes ----------------------------------------------

class NodeUnderTest {
 public:
  NodeUnderTest(const std::string& ns, std::vector<std::string> extra_args = {})
      : nh_(ns), proc_(args(ns, std::move(extra_args)), "node" + ns.substr(1) + ".log") {
    goal_sub_ = nh_.subscribe<geometry_msgs::PoseStamped>("move_base_simple/goal", 10, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      goals_.push_back(*m);
      cv_.notify_all();
    });
    marker_sub_ = nh_.subscribe<visualization_msgs::MarkerArray>("gvdtg/markers", 10, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      markers_.push_back(*m);
      cv_.notify_all();
    });
    status_sub_ = nh_.subscribe<std_msgs::String>("gvdtg/status", 50, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      statuses_.push_back(m->data);
      cv_.notify_all();
    });
    frontier_sub_ = nh_.subscribe<geometry_msgs::PoseArray>("gvdtg/frontiers", 10, [this](const auto& m) {
      std::lock_guard lock(mutex_);
      frontier_counts_.push_back(m->poses.size());
      cv_.notify_all();
    });
    map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    resume_pub_ = nh_.advertise<std_msgs::Bool>("gvdtg/resume", 1, true);
  }

  /// Publishes a map once the node is up and connected (its first status reached us), so no
  /// status it publishes in reaction is missed.
  void publishMap(const nav_msgs::OccupancyGrid& m) {
    waitFor(10.0, [&] { return !statuses_.empty(); });
    map_pub_.publish(m);
  }
  void resume(bool on) {
    std_msgs::Bool b;
    b.data = on;
    resume_pub_.publish(b);
  }
  /// Waits until `pred` holds (checked under the lock) or `timeout_s` passes.
  bool waitFor(double timeout_s, const std::function<bool()>& pred) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), pred);
  }
  bool sawStatus(const std::string& prefix) const {
    for (const auto& s : statuses_)
      if (s.rfind(prefix, 0) == 0) return true;
    return false;
  }
  std::string statusList() {
    std::lock_guard lock(mutex_);
    std::string all;
    for (const auto& s : statuses_) all += "[" + s + "] ";
    return all;
  }
  Process& process() { return proc_; }

  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<geometry_msgs::PoseStamped> goals_;
  std::vector<visualization_msgs::MarkerArray> markers_;
  std::vector<std::string> statuses_;
  std::vector<std::size_t> frontier_counts_;

 private:
  static std::vector<std::string> args(const std::string& ns, std::vector<std::string> extra) {
    std::vector<std::string> a = {GVDTG_EXPLORE_NODE, "__ns:=" + ns, "__name:=explore",
                                  "_planner:=" GVDTG_ROS_TEST_PLANNER, "_planner_frequency:=5.0"};
    for (auto& e : extra) a.push_back(std::move(e));
    return a;
  }
  ros::NodeHandle nh_;
  Process proc_;
  ros::Subscriber goal_sub_, marker_sub_, status_sub_, frontier_sub_;
  ros::Publisher map_pub_, resume_pub_;
};

const TestMaps& maps() {
  static const TestMaps m = makeMaps();
  return m;
}

constexpr double kFrontierTolM = 1.0;  // goals may stand off the frontier by the robot's clearance

bool markersHaveFrontiers(const std::vector<visualization_msgs::MarkerArray>& all) {
  for (const auto& arr : all)
    for (const auto& mk : arr.markers)
      if (mk.ns == "frontiers" && mk.action == visualization_msgs::Marker::ADD && !mk.points.empty()) return true;
  return false;
}

TEST(ExploreNode, PublishesAFrontierGoalMarkersAndDoneOnS1) {
  ASSERT_LT(maps().partial.count(gvdtg::CellState::Unknown), maps().partial.size());
  NodeUnderTest node("/s1");
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); }))
      << "no goal; statuses " << node.statusList() << "\nnode log:\n"
      << node.process().log();
  {
    std::lock_guard lock(node.mutex_);
    const auto& g = node.goals_.front();
    EXPECT_EQ(g.header.frame_id, "map");
    EXPECT_TRUE(goalAtFrontier(maps().partial, g.pose.position.x, g.pose.position.y, kFrontierTolM));
  }
  EXPECT_TRUE(node.waitFor(5.0, [&] { return markersHaveFrontiers(node.markers_); })) << "no frontier markers";
  EXPECT_TRUE(node.waitFor(5.0, [&] { return !node.frontier_counts_.empty() && node.frontier_counts_.back() > 0; }));
  EXPECT_TRUE(node.waitFor(5.0, [&] { return node.sawStatus("exploring"); })) << node.statusList();

  node.resume(false);
  EXPECT_TRUE(node.waitFor(5.0, [&] { return node.sawStatus("paused"); })) << node.statusList();
  node.resume(true);

  node.publishMap(toMsg(maps().full));
  EXPECT_TRUE(node.waitFor(15.0, [&] { return node.sawStatus("done"); }))
      << "statuses " << node.statusList() << "\nnode log:\n"
      << node.process().log();
  EXPECT_TRUE(node.process().running());
}

TEST(ExploreNode, ReanchorsTheSamePlannerWhenTheMapOriginAndSizeChange) {
  NodeUnderTest node("/grow");
  node.publishMap(toMsg(maps().partial));
  ASSERT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); })) << node.process().log();
  const gvdtg::OccupancyGrid bigger = padded(maps().partial, 20);  // SLAM grew the map left and down
  node.publishMap(toMsg(bigger));
  ASSERT_TRUE(node.waitFor(15.0, [&] {
    return node.process().log().find("planner re-anchored, kept") != std::string::npos;
  })) << node.process().log();
  // The goal in force (re-sent only when the target changes) is a frontier of the grown map.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  {
    std::lock_guard lock(node.mutex_);
    const auto& g = node.goals_.back();
    EXPECT_TRUE(goalAtFrontier(bigger, g.pose.position.x, g.pose.position.y, kFrontierTolM));
  }
  EXPECT_TRUE(node.process().running());
}

TEST(ExploreNode, RejectsAMapWithInconsistentDataSizeAndKeepsRunning) {
  NodeUnderTest node("/bad");
  auto bad = toMsg(maps().partial);
  bad.data.resize(bad.data.size() - 7);
  node.publishMap(bad);
  EXPECT_TRUE(node.waitFor(10.0, [&] { return node.sawStatus("error: map rejected"); }))
      << "statuses " << node.statusList() << "\n"
      << node.process().log();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(node.process().running()) << node.process().log();
  EXPECT_NE(node.process().log().find("map rejected"), std::string::npos);
  {
    std::lock_guard lock(node.mutex_);
    EXPECT_TRUE(node.goals_.empty());
  }
  node.publishMap(toMsg(maps().partial));  // a good map afterwards still works
  EXPECT_TRUE(node.waitFor(15.0, [&] { return !node.goals_.empty(); })) << node.process().log();
}

struct BadParam {
  std::string arg;
  std::string must_mention;
};

TEST(ExploreNode, BadParametersExitNonZeroNamingTheParameter) {
  const std::vector<BadParam> cases = {
      {"_planner_frequency:=-1.0", "planner_frequency"},
      {"_occupied_threshold:=150", "occupied_threshold"},
      {"_transform_tolerance:=not-a-number", "transform_tolerance"},
      {"_planner:=no-such-planner", "no-such-planner"},
  };
  int k = 0;
  for (const auto& c : cases) {
    NodeUnderTest node("/param" + std::to_string(k++), {c.arg});
    const int code = node.process().waitExit(15.0);
    EXPECT_GT(code, 0) << c.arg << " -> exit " << code << "\n" << node.process().log();
    EXPECT_NE(code, -1) << c.arg << ": node still running";
    const std::string log = node.process().log();
    EXPECT_NE(log.find("ERROR"), std::string::npos) << log;
    EXPECT_NE(log.find(c.must_mention), std::string::npos) << c.arg << ":\n" << log;
  }
}

}  // namespace

int main(int argc, char** argv) {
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
    const auto end = Clock::now() + std::chrono::seconds(kWatchdogSeconds);
    while (!finished && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!finished) {
      std::fprintf(stderr, "watchdog: test exceeded %d s; killing every child\n", kWatchdogSeconds);
      killAllNow();
      reapAll();
      _exit(3);
    }
  });

  int rc = 1;
  {
    Process roscore({GVDTG_ROSCORE, "-p", std::to_string(port)}, "roscore.log");
    ros::init(argc, argv, "gvdtg_node_test", ros::init_options::NoSigintHandler | ros::init_options::AnonymousName);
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
      tf2_ros::StaticTransformBroadcaster tf;
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = "map";
      t.child_frame_id = "base_link";
      t.transform.translation.x = maps().start.x;
      t.transform.translation.y = maps().start.y;
      t.transform.rotation.z = std::sin(maps().start.yaw / 2);
      t.transform.rotation.w = std::cos(maps().start.yaw / 2);
      tf.sendTransform(t);
      rc = RUN_ALL_TESTS();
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
