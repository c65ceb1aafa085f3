// SPDX-License-Identifier: BSD-3-Clause
// `gvdtg view DIR`: serves DIR/replay.jsonl and the replay viewer (viewer/) over HTTP on
// 127.0.0.1 and prints the URL. A small blocking server: one request per connection, GET and HEAD
// of a fixed set of files, nothing else.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "commands.hpp"
#include "gvdtg/common/error.hpp"

namespace gvdtg::cli {
namespace {

namespace fs = std::filesystem;

struct ViewOptions {
  std::string dir;
  int port = 0;
  std::string viewer_dir;
  long max_requests = 0;  // 0: serve until interrupted (tests stop after a few)
};

// Where the viewer's files are: --viewer-dir, $GVDTG_VIEWER_DIR, next to an installed binary
// (<prefix>/share/gvdtg/viewer), then the source tree this binary was built from.
fs::path findViewerDir(const std::string& flag) {
  std::vector<fs::path> tried;
  auto ok = [&tried](const fs::path& p) {
    tried.push_back(p);
    std::error_code ec;
    return fs::is_regular_file(p / "index.html", ec);
  };
  if (!flag.empty()) {
    if (ok(flag)) return flag;
    throw IoError("--viewer-dir '" + flag + "' holds no index.html");
  }
  if (const char* env = std::getenv("GVDTG_VIEWER_DIR"); env && *env) {
    if (ok(env)) return env;
    throw IoError(std::string("GVDTG_VIEWER_DIR '") + env + "' holds no index.html");
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "gvdtg" / "viewer";
    if (ok(installed)) return installed;
  }
#ifdef GVDTG_VIEWER_SOURCE_DIR
  if (ok(GVDTG_VIEWER_SOURCE_DIR)) return GVDTG_VIEWER_SOURCE_DIR;
#endif
  std::string list;
  for (const fs::path& p : tried) list += (list.empty() ? "" : ", ") + p.string();
  throw IoError("the viewer files (index.html) were not found; tried: " + list + "; pass --viewer-dir");
}

const char* contentType(const fs::path& p) {
  const std::string ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".jsonl") return "application/x-ndjson";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

std::optional<std::string> readWhole(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return ss.str();
}

bool sendAll(int fd, const std::string& data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

void respond(int fd, int code, const char* status, const char* type, const std::string& body, bool head) {
  std::string h = "HTTP/1.1 " + std::to_string(code) + " " + status + "\r\nContent-Type: " + type +
                  "\r\nContent-Length: " + std::to_string(body.size()) +
                  "\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n";
  if (!head) h += body;
  sendAll(fd, h);
}

class Server {
 public:
  Server(fs::path replay_dir, fs::path viewer_dir)
      : replay_dir_(std::move(replay_dir)), viewer_dir_(std::move(viewer_dir)) {
    // The URL path → file served. The set is fixed: nothing outside it is reachable.
    for (const auto& e : fs::directory_iterator(viewer_dir_)) {
      if (e.is_regular_file()) routes_["/" + e.path().filename().string()] = e.path();
    }
    routes_["/"] = viewer_dir_ / "index.html";
    routes_["/replay.jsonl"] = replay_dir_ / "replay.jsonl";
  }

  void handle(int fd) const {
    // Read the request head (up to 16 KiB), with a timeout so a silent client cannot hang us.
    timeval tv{5, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    std::string req;
    char buf[4096];
    while (req.find("\r\n\r\n") == std::string::npos && req.size() < 16384) {
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return;
      req.append(buf, static_cast<std::size_t>(n));
    }
    const std::size_t sp1 = req.find(' ');
    const std::size_t sp2 = sp1 == std::string::npos ? sp1 : req.find(' ', sp1 + 1);
    if (sp2 == std::string::npos) {
      respond(fd, 400, "Bad Request", "text/plain", "bad request\n", false);
      return;
    }
    const std::string method = req.substr(0, sp1);
    std::string target = req.substr(sp1 + 1, sp2 - sp1 - 1);
    if (const std::size_t qm = target.find_first_of("?#"); qm != std::string::npos) target.resize(qm);
    const bool head = method == "HEAD";
    if (method != "GET" && !head) {
      respond(fd, 405, "Method Not Allowed", "text/plain", "only GET and HEAD\n", false);
      return;
    }
    const auto it = routes_.find(target);
    if (it == routes_.end()) {
      respond(fd, 404, "Not Found", "text/plain", "not found: " + target + "\n", head);
      return;
    }
    const std::optional<std::string> body = readWhole(it->second);
    if (!body) {
      respond(fd, 404, "Not Found", "text/plain", "cannot read " + it->second.string() + "\n", head);
      return;
    }
    respond(fd, 200, "OK", contentType(it->second), *body, head);
  }

 private:
  fs::path replay_dir_, viewer_dir_;
  std::map<std::string, fs::path> routes_;
};

class Socket {
 public:
  explicit Socket(int fd) : fd_(fd) {}
  ~Socket() {
    if (fd_ >= 0) ::close(fd_);
  }
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_;
};

int runView(const ViewOptions& o) {
  const fs::path dir(o.dir);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError("'" + o.dir + "' is not a folder");
  if (!fs::is_regular_file(dir / "replay.jsonl", ec)) {
    throw IoError("'" + o.dir + "' holds no replay.jsonl: write one with gvdtg explore --replay --out " + o.dir);
  }
  if (o.max_requests < 0)
    throw InvalidParamsError("--max-requests " + std::to_string(o.max_requests) + " must be >= 0");
  if (o.port < 0 || o.port > 65535)
    throw InvalidParamsError("--port " + std::to_string(o.port) + " must be in [0, 65535]");
  const Server server(dir, findViewerDir(o.viewer_dir));

  const Socket listener(::socket(AF_INET, SOCK_STREAM, 0));
  if (listener.fd() < 0) throw IoError(std::string("socket(): ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(listener.fd(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<std::uint16_t>(o.port));
  if (::bind(listener.fd(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw IoError("cannot listen on 127.0.0.1:" + std::to_string(o.port) + ": " + std::strerror(errno));
  }
  if (::listen(listener.fd(), 16) != 0) throw IoError(std::string("listen(): ") + std::strerror(errno));
  socklen_t len = sizeof addr;
  ::getsockname(listener.fd(), reinterpret_cast<sockaddr*>(&addr), &len);
  std::printf("gvdtg view: %s at http://127.0.0.1:%d/?replay=replay.jsonl (Ctrl-C to stop)\n",
              (dir / "replay.jsonl").string().c_str(), ntohs(addr.sin_port));
  std::fflush(stdout);

  for (long served = 0; o.max_requests == 0 || served < o.max_requests; ++served) {
    const int fd = ::accept(listener.fd(), nullptr, nullptr);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      throw IoError(std::string("accept(): ") + std::strerror(errno));
    }
    const Socket client(fd);
    server.handle(client.fd());
  }
  return 0;
}

}  // namespace

void addViewCommand(CLI::App& app, Command& selected) {
  auto o = std::make_shared<ViewOptions>();
  CLI::App* cmd = app.add_subcommand(
      "view",
      "Serve DIR/replay.jsonl (from gvdtg explore --replay) and the replay viewer on 127.0.0.1; prints the URL");
  cmd->add_option("dir", o->dir, "folder holding replay.jsonl")->required();
  cmd->add_option("--port", o->port, "TCP port on 127.0.0.1 (0: a free port)")->capture_default_str();
  cmd->add_option(
      "--viewer-dir", o->viewer_dir,
      "folder of the viewer's files (default: $GVDTG_VIEWER_DIR, <prefix>/share/gvdtg/viewer, then the source tree)");
  cmd->add_option("--max-requests", o->max_requests, "stop after this many requests (0: never; for scripts)")
      ->capture_default_str();
  cmd->callback([o, &selected] { selected = [o] { return runView(*o); }; });
}

}  // namespace gvdtg::cli
