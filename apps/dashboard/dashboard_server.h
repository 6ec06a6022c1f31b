// ganglion/apps/dashboard/dashboard_server.h — the live dashboard's server: HTTP and WebSocket on Boost.Beast,
// on its own thread, fed by a run that never waits for it (docs/dashboard.md).
//
// Contract
//   DashboardServer(options) binds options.address:options.port (port 0: any free port; port() says which)
//   and starts one thread running the server's io_context. A bad address or a port in use is a ConfigError
//   naming it. The destructor closes every connection and joins the thread.
//   Feeding it (any thread; never blocks on a client):
//     set_hello(json)   the run's description, the first message every new WebSocket client gets.
//     publish(make)     a message, made by make() on the server's thread (so the feeder's thread only moves
//                       its data): kept as the latest (GET /api/state) and in a history of at most
//                       history_bytes (the oldest go first; a new client gets the history after the hello),
//                       and queued to every client. A client whose queue holds max_queued messages loses the
//                       oldest queued one: a slow client loses frames, the run loses nothing. When
//                       max_pending messages wait for the server's thread, publish drops the new one
//                       (dropped() counts both).
//     publish_image(make)  a JPEG, made by make() on the server's thread, kept as the latest camera image
//                       (GET /api/camera.jpg); an empty one leaves the last in place. The same pending bound.
//   Requests:
//     GET /, /index.html, /dashboard.js, /dashboard.css, /circuit.html, /circuit.js, /common.js   the pages: files read
//                       once, at construction, from options.static_dir (/ is options.page); no other path is
//                       ever mapped to the file system (404), so no request can reach a file outside it.
//     GET /api/state    the latest snapshot (204 before the first).
//     GET /api/camera.jpg  the latest camera image, image/jpeg (204 before the first).
//     GET /ws           a WebSocket: hello, history, then every snapshot, server to client. Its Origin header
//                       must be absent (a program) or be this server as the browser reached it
//                       ("http://" + Host); otherwise 403. At most max_clients at once (503 beyond). A client's
//                       message over max_message bytes closes it; other client messages are read and dropped.
//     POST /api/control  {"action": "..."} with "Authorization: Bearer TOKEN": 401 without the token, 400 on
//                       anything but a JSON object with a string "action" (the error names where, as
//                       control_action does), else the control handler's answer
//                       (200 with its JSON; a ConfigError from it is 409 with the message). Without a
//                       handler the page is read-only: 403.
//   Limits: at most max_connections sockets (more are closed at accept; when accepting fails, say for want of
//   file descriptors, it pauses 50 ms instead of spinning); a request's header within
//   header_limit bytes and its body within max_message, read within request_timeout (else 431/413/408, or
//   the socket is closed); keep-alive connections and WebSockets idle longer than idle_timeout are closed.
//   Malformed HTTP is a 400 and the connection closes. Every refusal leaves the server serving.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace ganglion::apps::dashboard {

struct DashboardOptions {
  std::string address = "127.0.0.1";  // loopback unless asked
  std::uint16_t port = 0;
  std::filesystem::path static_dir;   // index.html, dashboard.js, dashboard.css, circuit.html, circuit.js, common.js
  std::string page = "index.html";    // what GET / serves: the hexapod page, or circuit.html for ganglion-run
  std::string token;                  // the control token ("" = no control at all)
  std::size_t max_connections = 256;
  std::size_t max_clients = 32;       // WebSockets
  std::size_t max_queued = 64;        // snapshots waiting for one client
  std::size_t history_bytes = 4 << 20;  // messages kept for new clients
  std::size_t max_pending = 256;      // messages waiting for the server's thread
  std::size_t max_message = 16 * 1024;
  std::size_t header_limit = 8 * 1024;
  std::chrono::milliseconds request_timeout{10000};
  std::chrono::milliseconds idle_timeout{60000};
};

// Takes the action ("pause", "resume", "stop", "checkpoint", ...) on the server's thread, returns the
// answer's JSON text; throws ConfigError to refuse it (409).
using ControlHandler = std::function<std::string(const std::string& action)>;

class DashboardServer {
 public:
  explicit DashboardServer(DashboardOptions options, ControlHandler control = nullptr);
  ~DashboardServer();
  DashboardServer(const DashboardServer&) = delete;
  DashboardServer& operator=(const DashboardServer&) = delete;

  std::uint16_t port() const;
  void set_hello(std::string json);
  void publish(std::function<std::string()> make);
  void publish_image(std::function<std::string()> make);

  // Observers for tests and the load benchmark (any thread).
  std::size_t clients() const;
  std::uint64_t dropped() const;  // snapshots a slow client lost

  struct State;  // the server's shared state (dashboard_server.cc)

 private:
  std::unique_ptr<State> state_;
};

// A fresh control token: 128 random bits as 32 hex digits (std::random_device).
std::string make_token();

// "[ADDR:]PORT" (IPv6 as [ADDR]:PORT): the address (127.0.0.1 when none is given) and port, or ConfigError
// naming what is wrong.
std::pair<std::string, std::uint16_t> parse_listen_address(const std::string& text);

// A program's server options: `listen` parsed as above, the page from the shipped data's dashboard/ folder
// (runtime::find_data_file with `data_dir`), and the control token.
DashboardOptions dashboard_options(const std::string& listen, const std::filesystem::path& data_dir, std::string token);

// Writes the token to `file`, created afresh with mode 0600 before anything is written, so no other user
// ever reads it; ConfigError naming the file when it cannot.
void write_token_file(const std::filesystem::path& file, const std::string& token);

// The action of a POST /api/control body, {"action": "..."}, read as a located JSON tree (runtime/config_tree.h):
// ConfigError "request body:1:12: field 'action': expected a string, got 3" when the body is not JSON, not an
// object, or lacks a string "action". Other keys are ignored.
inline constexpr const char* kControlBodyName = "request body";
std::string control_action(std::string_view body);

// The controls every run has, for a ControlHandler: "pause" and "resume" set `paused` (the run reads it at
// its tick boundaries), "stop" clears it and sends the program SIGTERM, the stop that kill gives, answering
// `stop_result`. The answer's JSON, or nullopt for any other action (the caller's own, or a refusal).
std::optional<std::string> run_control(const std::string& action, std::atomic<bool>& paused,
                                       const std::string& stop_result);

// Where the page is, for a program's start-up line: http://ADDR:PORT/ (IPv6 in brackets).
std::string page_url(const std::string& address, std::uint16_t port);

}  // namespace ganglion::apps::dashboard
