#include "web_server.hpp"

#include <httplib.h>
#include <netdb.h>
#include <sys/socket.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace swarmsweep::monitor {

std::filesystem::path default_web_dir() {
  if (const char* env = std::getenv("SWARMSWEEP_WEB_DIR")) return env;
  return SWARMSWEEP_WEB_DIR;
}

namespace {
struct Asset {
  std::string body, type;
};

Asset load_asset(const std::filesystem::path& file, const std::string& type) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("the web page's file " + file.string() + " is missing (set SWARMSWEEP_WEB_DIR?)");
  std::stringstream s;
  s << in.rdbuf();
  return {s.str(), type};
}

std::string sse(const Event& e) { return "event: " + e.kind + "\ndata: " + e.data + "\n\n"; }

// Each event stream holds a pool thread while it is open; the rest stay for pages and controls.
constexpr int kThreads = 32;
constexpr int kMaxStreams = 24;

std::string error_json(const std::string& what) { return nlohmann::json{{"error", what}}.dump(); }
}  // namespace

struct WebServer::Impl {
  EventHub& hub;
  std::shared_ptr<spdlog::logger> log;
  std::map<std::string, Asset> assets;
  httplib::Server server;
  std::thread thread;
  std::atomic<bool> stopping{false};
  std::atomic<int> streams{0};
  std::function<std::string(const std::string&)> control;

  Impl(EventHub& h, std::shared_ptr<spdlog::logger> l) : hub(h), log(std::move(l)) {}
};

WebServer::WebServer(EventHub& hub, const std::filesystem::path& web_dir, std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>(hub, std::move(log))) {
  auto& m = *impl_;
  m.assets["/"] = load_asset(web_dir / "index.html", "text/html; charset=utf-8");
  m.assets["/app.js"] = load_asset(web_dir / "app.js", "text/javascript; charset=utf-8");
  m.assets["/style.css"] = load_asset(web_dir / "style.css", "text/css; charset=utf-8");
  m.server.new_task_queue = [] { return new httplib::ThreadPool(kThreads); };
  // httplib's default also sets SO_REUSEPORT, which lets a second monitor share a port in use
  // (and take half its requests): only SO_REUSEADDR, so that a port in use is an error.
  m.server.set_socket_options([](int sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // A browser that stops reading is dropped after this long instead of holding its thread.
  m.server.set_write_timeout(2, 0);
  for (const auto& [path, asset] : m.assets) {
    m.server.Get(path, [&m, path = path](const httplib::Request&, httplib::Response& res) {
      const auto& a = m.assets.at(path);
      res.set_content(a.body, a.type);
      res.set_header("Cache-Control", "no-cache");
    });
  }
  m.server.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
  m.server.Get("/events", [&m](const httplib::Request&, httplib::Response& res) {
    if (m.streams.fetch_add(1) >= kMaxStreams) {
      m.streams.fetch_sub(1);
      res.status = 503;
      res.set_content(error_json("too many viewers: at most " + std::to_string(kMaxStreams) + " event streams"),
                      "application/json");
      return;
    }
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    res.set_chunked_content_provider("text/event-stream", [&m, seen = std::uint64_t{0}](std::size_t, httplib::DataSink& sink) mutable {
      if (m.stopping) {
        sink.done();
        return true;
      }
      const auto events = m.hub.wait_newer(seen, std::chrono::milliseconds(500));
      std::string chunk;
      for (const auto& e : events) chunk += sse(e);
      if (chunk.empty()) chunk = ": keep-alive\n\n";
      if (!sink.write(chunk.data(), chunk.size())) return false;
      if (m.hub.closed()) {
        // Everything up to the close has been sent: the stream ends with the run.
        const auto rest = m.hub.wait_newer(seen, std::chrono::milliseconds(0));
        std::string tail;
        for (const auto& e : rest) tail += sse(e);
        if (!tail.empty() && !sink.write(tail.data(), tail.size())) return false;
        sink.done();
      }
      return true;
    }, [&m](bool) { m.streams.fetch_sub(1); });
  });
  m.server.Get("/api/state", [&m](const httplib::Request&, httplib::Response& res) {
    std::string body = "{";
    bool first = true;
    for (const auto& [kind, json] : m.hub.snapshot()) {
      body += (first ? "\"" : ",\"") + kind + "\":" + json;
      first = false;
    }
    body += std::string(first ? "" : ",") + "\"closed\":" + (m.hub.closed() ? "true" : "false") + "}";
    res.set_content(body, "application/json");
  });
  m.server.Post("/api/control", [&m](const httplib::Request& req, httplib::Response& res) {
    if (!m.control) {
      res.status = 404;
      res.set_content(error_json("no controls: this is a live run"), "application/json");
      return;
    }
    // Only JSON: a cross-site form cannot send it without the browser asking this server first.
    if (req.get_header_value("Content-Type").rfind("application/json", 0) != 0) {
      res.status = 415;
      res.set_content(error_json("controls are JSON (Content-Type: application/json)"), "application/json");
      return;
    }
    try {
      res.set_content(m.control(req.body), "application/json");
    } catch (const std::exception& e) {
      res.status = 400;
      res.set_content(error_json(e.what()), "application/json");
    }
  });
}

WebServer::~WebServer() { stop(); }

void WebServer::on_control(std::function<std::string(const std::string&)> handler) { impl_->control = std::move(handler); }

namespace {
// Why a bind failed, as far as can be told: httplib returns only false, but leaves bind's errno.
std::string bind_failure(const std::string& host, int port, int error) {
  addrinfo hints{};
  hints.ai_flags = AI_PASSIVE;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int gai = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (found) ::freeaddrinfo(found);
  const std::string where = "cannot serve http on " + host + ":" + std::to_string(port);
  if (gai != 0) return where + ": '" + host + "' is not an address (" + ::gai_strerror(gai) + ")";
  if (error == EADDRNOTAVAIL) return where + ": " + host + " is not an address of this machine";
  if (error == EADDRINUSE) return where + ": port in use";
  if (error == EACCES) return where + ": not allowed (ports below 1024 need privileges)";
  return where + (error ? std::string(": ") + std::strerror(error) : std::string(" (port in use?)"));
}
}  // namespace

int WebServer::start(const std::string& host, int port) {
  auto& m = *impl_;
  errno = 0;
  const int bound = port == 0 ? m.server.bind_to_any_port(host) : (m.server.bind_to_port(host, port) ? port : -1);
  if (bound < 0) throw std::runtime_error(bind_failure(host, port, errno));
  m.thread = std::thread([&m] { m.server.listen_after_bind(); });
  // httplib's stop() does nothing until the server listens: wait for it, so that stop() always ends.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!m.server.is_running()) {
    if (std::chrono::steady_clock::now() > give_up) {
      m.thread.detach();
      throw std::runtime_error("the http server on " + host + ":" + std::to_string(bound) + " did not start");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return bound;
}

void WebServer::stop() {
  auto& m = *impl_;
  m.stopping = true;
  m.server.stop();
  if (m.thread.joinable()) m.thread.join();
}

}  // namespace swarmsweep::monitor
