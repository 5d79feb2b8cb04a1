// `pushgrasp serve`'s HTTP server (docs/serve.md): the page's files from memory and the workbench's
// JSON API, on one loopback address unless a remote host is asked for explicitly. A single-user local
// tool: no authentication, no TLS.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace pushgrasp::serve {

// The largest upload (a drawing or a scenario): bigger ones are refused with 413 before any is stored.
inline constexpr std::size_t kMaxUploadBytes = 8u << 20;

struct ServerOptions {
  std::string config;            // the scenario a new session opens; empty: the bundled default.yaml
  std::string host = "127.0.0.1";
  int port = 8080;               // 0: any free port (Port() says which)
  bool allow_remote = false;     // a host that is not loopback is refused unless this is set
  int threads = 0;               // of every job (0: every core)
};

// Whether `host` is a loopback address (127.0.0.0/8, ::1, localhost).
bool IsLoopback(const std::string& host);

class Server {
 public:
  // Creates the sessions' temporary folder ($TMPDIR/pushgrasp-serve-XXXXXX) and binds the port.
  // Throws InputError naming --host or --port if it cannot.
  explicit Server(ServerOptions options);
  ~Server();  // stops, cancels every job and removes the temporary folder
  int Port() const;
  const std::filesystem::path& Folder() const;  // the sessions' temporary folder
  void Run();   // serves until Stop()
  void Stop();  // from any thread

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pushgrasp::serve
