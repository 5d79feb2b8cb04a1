// The HTTP side of `pushgrasp serve` (server.h): routes to the workbench's calls, the page's files
// from memory, JSON errors for what the routes never see (an oversized body, an unknown path).
#include "server.h"

#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <system_error>

#include "assets.h"
#include "pushgrasp/evaluator/error.h"
#include "workbench.h"
// Last: it includes <resolv.h>, whose `_res` macro breaks Eigen's headers included after it.
#include <httplib.h>

namespace pushgrasp::serve {

namespace fs = std::filesystem;

bool IsLoopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

namespace {

std::string ContentType(std::string_view name) {
  const auto ends = [&](std::string_view suffix) {
    return name.size() >= suffix.size() && name.substr(name.size() - suffix.size()) == suffix;
  };
  if (ends(".html")) return "text/html; charset=utf-8";
  if (ends(".js")) return "text/javascript; charset=utf-8";
  if (ends(".css")) return "text/css; charset=utf-8";
  if (ends(".svg")) return "image/svg+xml";
  if (ends(".png")) return "image/png";
  return "application/octet-stream";
}

void Send(httplib::Response& res, const Reply& reply) {
  res.status = reply.status;
  res.set_content(reply.body, reply.content_type.c_str());
  if (!reply.filename.empty()) res.set_header("Content-Disposition", "attachment; filename=\"" + reply.filename + "\"");
}

// The session a request belongs to: its X-Pushgrasp-Session header, or ?session= (downloads, which
// the page opens as links).
std::string SessionOf(const httplib::Request& req) {
  if (req.has_header("X-Pushgrasp-Session")) return req.get_header_value("X-Pushgrasp-Session");
  return req.get_param_value("session");
}

fs::path MakeFolder() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = (fs::path(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") / "pushgrasp-serve-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr)
    throw InputError("cannot create the sessions' temporary folder " + pattern + " (set TMPDIR to a writable folder): " +
                     std::generic_category().message(errno));
  return pattern;
}

}  // namespace

struct Server::Impl {
  ServerOptions options;
  fs::path folder;
  std::unique_ptr<Workbench> workbench;
  httplib::Server http;
  int port = 0;
};

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = std::move(options);
  if (!s.options.allow_remote && !IsLoopback(s.options.host))
    throw InputError("--host " + s.options.host +
                     ": not a loopback address; pushgrasp serve has no authentication, so it listens on 127.0.0.1 "
                     "unless --allow-remote is given as well");
  if (s.options.port < 0 || s.options.port > 65535)
    throw InputError("--port " + std::to_string(s.options.port) + ": must be from 1 to 65535 (0: any free port)");
  s.folder = MakeFolder();
  s.workbench = std::make_unique<Workbench>(WorkbenchOptions{s.options.config, s.folder, s.options.threads});
  Workbench& w = *s.workbench;
  httplib::Server& http = s.http;
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which lets a second server take the same
  // port and split the requests with the first instead of failing.
  http.set_socket_options([](socket_t socket) {
    const int yes = 1;
    setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  http.set_payload_max_length(kMaxUploadBytes);
  http.set_read_timeout(10);  // a client that stops sending mid-request frees its worker
  http.set_keep_alive_max_count(100);

  for (const Asset& a : WebAssets()) {
    std::string route = "/";
    if (a.name != "index.html") route += a.name;
    http.Get(route, [&a](const httplib::Request&, httplib::Response& res) {
      res.set_content(std::string(a.content), ContentType(a.name).c_str());
      res.set_header("Cache-Control", "no-cache");
    });
  }
  const auto post = [&](const std::string& route, auto call) {
    http.Post(route, [&w, call](const httplib::Request& req, httplib::Response& res) { Send(res, call(w, req)); });
  };
  post("/api/session", [](Workbench& w, const httplib::Request&) { return w.NewSession(); });
  post("/api/open", [](Workbench& w, const httplib::Request& req) {
    return req.has_param("name") ? w.Upload(SessionOf(req), req.get_param_value("name"), req.body)
                                 : w.OpenBundled(SessionOf(req), req.body);
  });
  post("/api/set", [](Workbench& w, const httplib::Request& req) { return w.Set(SessionOf(req), req.body); });
  post("/api/rank", [](Workbench& w, const httplib::Request& req) { return w.StartRank(SessionOf(req), req.body); });
  post("/api/evaluate", [](Workbench& w, const httplib::Request& req) { return w.StartEvaluate(SessionOf(req), req.body); });
  post("/api/plan", [](Workbench& w, const httplib::Request& req) { return w.StartPlan(SessionOf(req), req.body); });
  post("/api/tradeoff", [](Workbench& w, const httplib::Request& req) { return w.StartTradeoff(SessionOf(req), req.body); });
  post("/api/runs", [](Workbench& w, const httplib::Request& req) { return w.Runs(SessionOf(req), req.body); });
  post("/api/cancel", [](Workbench& w, const httplib::Request& req) { return w.Cancel(SessionOf(req)); });
  http.Get("/api/state", [&w](const httplib::Request& req, httplib::Response& res) { Send(res, w.State(SessionOf(req))); });
  http.Get("/api/job", [&w](const httplib::Request& req, httplib::Response& res) { Send(res, w.Job(SessionOf(req))); });
  http.Get(R"(/api/download/(.*))", [&w](const httplib::Request& req, httplib::Response& res) {
    Send(res, w.Download(SessionOf(req), req.matches[1]));
  });

  // What no route answered: a JSON error saying what is wrong.
  http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    std::string message = "HTTP " + std::to_string(res.status);
    if (res.status == 413)
      message = "the upload is larger than the limit of " + std::to_string(kMaxUploadBytes >> 20) + " MiB";
    else if (res.status == 404)
      message = req.method + " " + req.path + ": no such page or API call (docs/serve.md lists them)";
    else if (res.status == 400)
      message = "malformed HTTP request";
    Send(res, ErrorReply(res.status, message));
    return httplib::Server::HandlerResponse::Handled;
  }));
  http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr error) {
    std::string message = "internal error";
    try {
      std::rethrow_exception(error);
    } catch (const InputError& e) {
      Send(res, ErrorReply(400, e.what(), e.field()));
      return;
    } catch (const std::exception& e) {
      message += std::string(": ") + e.what();
    } catch (...) {
    }
    Send(res, ErrorReply(500, message));
  });

  if (s.options.port == 0) {
    s.port = http.bind_to_any_port(s.options.host);
  } else {
    s.port = http.bind_to_port(s.options.host, s.options.port) ? s.options.port : -1;
  }
  if (s.port <= 0) {
    std::error_code ignored;
    s.workbench.reset();
    fs::remove_all(s.folder, ignored);
    throw InputError("--port " + std::to_string(s.options.port) + ": cannot listen on " + s.options.host + ":" +
                     std::to_string(s.options.port) + " (in use, or not an address of this machine); try another --port, or 0 for any free one");
  }
}

Server::~Server() {
  Stop();
  impl_->workbench.reset();  // cancels and joins the jobs, removes the sessions' folders
  std::error_code ignored;
  fs::remove_all(impl_->folder, ignored);
}

int Server::Port() const { return impl_->port; }
const fs::path& Server::Folder() const { return impl_->folder; }
void Server::Run() { impl_->http.listen_after_bind(); }
void Server::Stop() { impl_->http.stop(); }

}  // namespace pushgrasp::serve
