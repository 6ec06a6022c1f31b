#include "apps/dashboard/dashboard_server.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <charconv>
#include <deque>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "runtime/config_tree.h"
#include "runtime/data_directory.h"
#include "runtime/types.h"

namespace ganglion::apps::dashboard {
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Message = std::shared_ptr<const std::string>;

class WsSession;

// Everything below runs on the server's one thread, except publish(), set_hello() and the atomics. The
// atomics come first: a session's destructor, which may run while the io_context is destroyed, touches only
// them.
struct DashboardServer::State {
  std::atomic<std::size_t> connections{0};
  std::atomic<std::size_t> clients{0};
  std::atomic<std::size_t> pending{0};
  std::atomic<std::uint64_t> dropped{0};
  std::uint16_t port = 0;  // bound, before the thread starts
  DashboardOptions options;
  ControlHandler control;
  net::io_context io{1};
  tcp::acceptor acceptor{io};
  net::steady_timer accept_pause{io};
  std::map<std::string, std::pair<std::string, std::string>> files;  // path → (content type, bytes)
  Message hello;
  Message latest;
  std::string image;  // the latest camera JPEG
  std::deque<Message> history;
  std::size_t history_bytes = 0;
  std::vector<std::weak_ptr<WsSession>> sessions;
  std::thread thread;

  void accept();
  void deliver(const Message& message);
  // Runs work on the server's thread, unless max_pending jobs wait already (then it is dropped and counted).
  void post_bounded(std::function<void()> work);
};

namespace {

http::response<http::string_body> response(http::status status, unsigned version, bool keep_alive,
                                           std::string body, const std::string& type = "application/json") {
  http::response<http::string_body> res{status, version};
  res.set(http::field::server, "ganglion-dashboard");
  res.set(http::field::content_type, type);
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Content-Security-Policy", "default-src 'self'; connect-src 'self'; img-src 'self' data:");
  res.keep_alive(keep_alive);
  res.body() = std::move(body);
  res.prepare_payload();
  return res;
}

std::string error_json(const std::string& text) { return nlohmann::json{{"error", text}}.dump(); }

}  // namespace

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, DashboardServer::State& state) : ws_(std::move(socket)), state_(state) {
    ++state_.connections;
    ++state_.clients;
  }
  ~WsSession() {
    --state_.clients;
    --state_.connections;
  }

  void accept(http::request<http::string_body> request) {
    request_ = std::move(request);
    beast::get_lowest_layer(ws_).expires_never();  // the WebSocket's own timeouts from here on
    websocket::stream_base::timeout timeout = websocket::stream_base::timeout::suggested(beast::role_type::server);
    timeout.idle_timeout = state_.options.idle_timeout;
    timeout.keep_alive_pings = true;
    ws_.set_option(timeout);
    ws_.read_message_max(state_.options.max_message);
    ws_.text(true);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code error) {
      if (!error) self->on_accept();
    });
  }

  // A message for this client; the oldest waiting one goes when the queue is full (never the one being sent).
  void enqueue(const Message& message, bool droppable = true) {
    if (droppable && queue_.size() >= state_.options.max_queued && queue_.size() > (writing_ ? 1u : 0u)) {
      queue_.erase(queue_.begin() + (writing_ ? 1 : 0));
      ++state_.dropped;
    }
    queue_.push_back(message);
    if (!writing_) write_next();
  }

 private:
  void on_accept() {
    state_.sessions.push_back(weak_from_this());
    if (state_.hello) enqueue(state_.hello, false);
    for (const Message& m : state_.history) enqueue(m, false);
    read();
  }

  // Client messages are read (so pings, closes and the size limit work) and dropped.
  void read() {
    ws_.async_read(input_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      if (error) return;  // closed, too big, or idle: the session ends
      self->input_.consume(self->input_.size());
      self->read();
    });
  }

  void write_next() {
    writing_ = true;
    ws_.async_write(net::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code error, std::size_t) {
      self->queue_.pop_front();
      self->writing_ = false;
      if (!error && !self->queue_.empty()) self->write_next();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  DashboardServer::State& state_;
  http::request<http::string_body> request_;
  beast::flat_buffer input_;
  std::deque<Message> queue_;
  bool writing_ = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, DashboardServer::State& state) : stream_(std::move(socket)), state_(state) {
    ++state_.connections;
  }
  ~HttpSession() { --state_.connections; }

  void start() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); });
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(state_.options.header_limit));
    parser_->body_limit(state_.options.max_message);
    stream_.expires_after(state_.options.request_timeout);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      self->on_read(error);
    });
  }

  void on_read(beast::error_code error) {
    if (error == http::error::end_of_stream || error == beast::error::timeout || error == net::error::eof ||
        error == net::error::connection_reset || error == net::error::operation_aborted) {
      close();
      return;
    }
    if (error == http::error::body_limit) return send(response(http::status::payload_too_large, 11, false, error_json("request body too large")), true);
    if (error == http::error::header_limit) {
      return send(response(http::status::request_header_fields_too_large, 11, false, error_json("request header too large")), true);
    }
    if (error) return send(response(http::status::bad_request, 11, false, error_json("malformed request")), true);
    http::request<http::string_body> request = parser_->release();
    if (websocket::is_upgrade(request)) return upgrade(std::move(request));
    const bool keep_alive = request.keep_alive();
    send(handle(request), !keep_alive);
  }

  void upgrade(http::request<http::string_body> request) {
    const std::string origin(request[http::field::origin]);
    const std::string host(request[http::field::host]);
    if (request.target() != "/ws") {
      return send(response(http::status::not_found, request.version(), false, error_json("no WebSocket here")), true);
    }
    if (!origin.empty() && origin != "http://" + host) {
      return send(response(http::status::forbidden, request.version(), false, error_json("foreign origin " + origin)), true);
    }
    if (state_.clients.load() >= state_.options.max_clients) {
      return send(response(http::status::service_unavailable, request.version(), false, error_json("too many clients")),
                  true);
    }
    std::make_shared<WsSession>(stream_.release_socket(), state_)->accept(std::move(request));
  }

  http::response<http::string_body> handle(const http::request<http::string_body>& request) {
    const unsigned version = request.version();
    const bool keep_alive = request.keep_alive();
    const std::string target(request.target());
    if (target == "/api/control") {
      if (request.method() != http::verb::post) {
        return response(http::status::method_not_allowed, version, keep_alive, error_json("use POST"));
      }
      return control(request);
    }
    if (request.method() != http::verb::get) {
      return response(http::status::method_not_allowed, version, keep_alive, error_json("use GET"));
    }
    if (target == "/api/state") {
      if (!state_.latest) return response(http::status::no_content, version, keep_alive, "");
      return response(http::status::ok, version, keep_alive, *state_.latest);
    }
    if (target == "/api/camera.jpg" || target.rfind("/api/camera.jpg?", 0) == 0) {  // ?N: the page's cache-buster
      if (state_.image.empty()) return response(http::status::no_content, version, keep_alive, "");
      return response(http::status::ok, version, keep_alive, state_.image, "image/jpeg");
    }
    const auto file = state_.files.find(target == "/" ? "/" + state_.options.page : target);
    if (file == state_.files.end()) return response(http::status::not_found, version, keep_alive, error_json("not found"));
    return response(http::status::ok, version, keep_alive, file->second.second, file->second.first);
  }

  http::response<http::string_body> control(const http::request<http::string_body>& request) {
    const unsigned version = request.version();
    const bool keep_alive = request.keep_alive();
    if (!state_.control || state_.options.token.empty()) {
      return response(http::status::forbidden, version, keep_alive, error_json("this dashboard is read-only"));
    }
    if (request[http::field::authorization] != "Bearer " + state_.options.token) {
      return response(http::status::unauthorized, version, keep_alive, error_json("a control request needs the token"));
    }
    std::string action;
    try {
      action = control_action(request.body());
    } catch (const ConfigError& e) {
      return response(http::status::bad_request, version, keep_alive, error_json(e.what()));
    }
    try {
      return response(http::status::ok, version, keep_alive, state_.control(action));
    } catch (const ConfigError& e) {
      return response(http::status::conflict, version, keep_alive, error_json(e.what()));
    }
  }

  void send(http::response<http::string_body> res, bool close_after) {
    auto message = std::make_shared<http::response<http::string_body>>(std::move(res));
    http::async_write(stream_, *message,
                      [self = shared_from_this(), message, close_after](beast::error_code error, std::size_t) {
                        if (error || close_after) return self->close();
                        self->read();
                      });
  }

  void close() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
    stream_.socket().close(ignored);
  }

  beast::tcp_stream stream_;
  DashboardServer::State& state_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void DashboardServer::State::accept() {
  acceptor.async_accept([this](beast::error_code error, tcp::socket socket) {
    if (error == net::error::operation_aborted) return;  // closing
    if (error) {
      // Out of file descriptors, say: try again shortly instead of spinning, while timeouts free some.
      accept_pause.expires_after(std::chrono::milliseconds(50));
      accept_pause.async_wait([this](beast::error_code e) {
        if (!e) accept();
      });
      return;
    }
    if (connections.load() >= options.max_connections) {
      beast::error_code ignored;
      socket.close(ignored);
      ++dropped;
    } else {
      std::make_shared<HttpSession>(std::move(socket), *this)->start();
    }
    accept();
  });
}

void DashboardServer::State::deliver(const Message& message) {
  latest = message;
  history.push_back(message);
  history_bytes += message->size();
  while (history_bytes > options.history_bytes && history.size() > 1) {
    history_bytes -= history.front()->size();
    history.pop_front();
  }
  std::size_t live = 0;
  for (std::size_t i = 0; i < sessions.size(); ++i) {
    if (auto session = sessions[i].lock()) {
      session->enqueue(message);
      sessions[live++] = sessions[i];
    }
  }
  sessions.resize(live);
}

namespace {

std::string read_whole(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string() + ": the dashboard's page file cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

DashboardServer::DashboardServer(DashboardOptions options, ControlHandler control) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.options = std::move(options);
  s.control = std::move(control);
  for (const auto& [name, type] : {std::pair{"index.html", "text/html; charset=utf-8"},
                                   std::pair{"dashboard.js", "text/javascript; charset=utf-8"},
                                   std::pair{"dashboard.css", "text/css; charset=utf-8"},
                                   std::pair{"circuit.html", "text/html; charset=utf-8"},
                                   std::pair{"circuit.js", "text/javascript; charset=utf-8"},
                                   std::pair{"common.js", "text/javascript; charset=utf-8"}}) {
    s.files["/" + std::string(name)] = {type, read_whole(s.options.static_dir / name)};
  }
  if (s.files.count("/" + s.options.page) == 0) {
    throw ConfigError("--serve", "page", "'" + s.options.page + "' is not one of the dashboard's pages");
  }
  beast::error_code error;
  const net::ip::address address = net::ip::make_address(s.options.address, error);
  if (error) throw ConfigError("--serve", "address", "'" + s.options.address + "' is not an IP address");
  const tcp::endpoint endpoint(address, s.options.port);
  s.acceptor.open(endpoint.protocol(), error);
  if (!error) s.acceptor.set_option(net::socket_base::reuse_address(true), error);
  if (!error) s.acceptor.bind(endpoint, error);
  if (!error) s.acceptor.listen(net::socket_base::max_listen_connections, error);
  if (error) {
    throw ConfigError("--serve", "address",
                      "cannot listen on " + s.options.address + ":" + std::to_string(s.options.port) + ": " + error.message());
  }
  s.port = s.acceptor.local_endpoint().port();
  s.accept();
  s.thread = std::thread([&s] { s.io.run(); });
}

DashboardServer::~DashboardServer() {
  State& s = *state_;
  net::post(s.io, [&s] {
    beast::error_code ignored;
    s.acceptor.close(ignored);
    s.accept_pause.cancel();
    s.io.stop();
  });
  if (s.thread.joinable()) s.thread.join();
}

std::uint16_t DashboardServer::port() const { return state_->port; }

void DashboardServer::set_hello(std::string json) {
  State& s = *state_;
  auto message = std::make_shared<const std::string>(std::move(json));
  net::post(s.io, [&s, message] { s.hello = message; });
}

void DashboardServer::State::post_bounded(std::function<void()> work) {
  if (pending.load() >= options.max_pending) {
    ++dropped;
    return;
  }
  ++pending;
  net::post(io, [this, work = std::move(work)] {
    --pending;
    work();
  });
}

void DashboardServer::publish(std::function<std::string()> make) {
  State& s = *state_;
  s.post_bounded([&s, make = std::move(make)] { s.deliver(std::make_shared<const std::string>(make())); });
}

void DashboardServer::publish_image(std::function<std::string()> make) {
  State& s = *state_;
  s.post_bounded([&s, make = std::move(make)] {
    std::string jpeg = make();
    if (!jpeg.empty()) s.image = std::move(jpeg);
  });
}

std::size_t DashboardServer::clients() const { return state_->clients.load(); }
std::uint64_t DashboardServer::dropped() const { return state_->dropped.load(); }

std::string control_action(std::string_view body) {
  const runtime::ConfigNode tree = runtime::parse_json(body, kControlBodyName);
  runtime::ConfigMap request(tree, "", "a control request {\"action\": \"...\"}");
  const runtime::ConfigNode& action = request.scalar_node("action", "a string");
  if (!action.quoted) runtime::config_fail(action.location, "action", "expected a string, got " + action.scalar);
  return action.scalar;
}

std::string make_token() {
  std::random_device device;
  std::string token;
  static constexpr char kHex[] = "0123456789abcdef";
  for (int i = 0; i < 8; ++i) {
    const std::uint32_t word = device();
    for (int k = 0; k < 4; ++k) token += kHex[(word >> (4 * k)) & 0xF];
  }
  return token;
}

std::pair<std::string, std::uint16_t> parse_listen_address(const std::string& text) {
  std::string address = "127.0.0.1";
  std::string port = text;
  if (!text.empty() && text.front() == '[') {  // [IPv6]:PORT
    const auto close = text.find("]:");
    if (close == std::string::npos) throw ConfigError("--serve", "address", "'" + text + "': expected [ADDRESS]:PORT");
    address = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    address = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535) {
    throw ConfigError("--serve", "port", "'" + port + "' is not a port number (0..65535)");
  }
  beast::error_code error;
  net::ip::make_address(address, error);
  if (error) throw ConfigError("--serve", "address", "'" + address + "' is not an IP address");
  return {address, static_cast<std::uint16_t>(value)};
}

DashboardOptions dashboard_options(const std::string& listen, const std::filesystem::path& data_dir, std::string token) {
  DashboardOptions o;
  const auto [address, port] = parse_listen_address(listen);
  o.address = address;
  o.port = port;
  o.static_dir = runtime::find_data_file("dashboard", data_dir);
  o.token = std::move(token);
  return o;
}

void write_token_file(const std::filesystem::path& file, const std::string& token) {
  ::unlink(file.c_str());
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw ConfigError(file.string() + ": cannot create the dashboard's token file");
  const std::string text = token + "\n";
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!ok) throw ConfigError(file.string() + ": cannot write the dashboard's token file");
}

std::optional<std::string> run_control(const std::string& action, std::atomic<bool>& paused,
                                       const std::string& stop_result) {
  if (action == "pause") {
    paused = true;
    return nlohmann::json{{"result", "paused at the next tick boundary"}}.dump();
  }
  if (action == "resume") {
    paused = false;
    return nlohmann::json{{"result", "running"}}.dump();
  }
  if (action == "stop") {
    paused = false;
    ::kill(::getpid(), SIGTERM);
    return nlohmann::json{{"result", stop_result}}.dump();
  }
  return std::nullopt;
}

std::string page_url(const std::string& address, std::uint16_t port) {
  const std::string host = address.find(':') != std::string::npos ? "[" + address + "]" : address;
  return "http://" + host + ":" + std::to_string(port) + "/";
}

}  // namespace ganglion::apps::dashboard
