// Tests of the live dashboard: the server's page, API, WebSocket and limits (apps/dashboard/dashboard_server.h),
// and the dashboard of a learn run end to end (apps/hexapod/hexapod_dashboard.h).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#if GANGLION_HAVE_MUJOCO
#include <opencv2/imgcodecs.hpp>
#endif

#include "app_test_support.h"
#include "apps/dashboard/dashboard_server.h"
#include "runtime/data_directory.h"
#include "runtime/types.h"

namespace ganglion::apps::dashboard {
namespace {
namespace fs = std::filesystem;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using hexapod::test_support::slurp;

DashboardOptions test_options() {
  DashboardOptions o;
  o.static_dir = runtime::find_data_file("dashboard");
  o.token = "secret-token";
  return o;
}

// One HTTP exchange on a fresh connection: the status and the body.
std::pair<int, std::string> exchange(std::uint16_t port, http::verb verb, const std::string& target,
                                     const std::string& body = "", const std::string& authorization = "") {
  net::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> request{verb, target, 11};
  request.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  if (!authorization.empty()) request.set(http::field::authorization, authorization);
  request.body() = body;
  request.prepare_payload();
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(stream, buffer, response);
  return {static_cast<int>(response.result_int()), response.body()};
}

// Raw bytes in, the first line of the answer out ("" when the server closed without one).
std::string raw_exchange(std::uint16_t port, const std::string& bytes) {
  net::io_context io;
  tcp::socket socket(io);
  socket.connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port));
  beast::error_code error;
  net::write(socket, net::buffer(bytes), error);  // the server may answer and close before it has read all
  std::string answer(256, '\0');
  const std::size_t n = socket.read_some(net::buffer(answer), error);
  answer.resize(n);
  return answer.substr(0, answer.find("\r\n"));
}

TEST(DashboardServer, ServesItsPageAndNoOtherPath) {
  DashboardServer server(test_options());
  const auto [status, page] = exchange(server.port(), http::verb::get, "/");
  EXPECT_EQ(status, 200);
  EXPECT_NE(page.find("<title>ganglion dashboard</title>"), std::string::npos);
  EXPECT_EQ(exchange(server.port(), http::verb::get, "/dashboard.js").first, 200);
  EXPECT_EQ(exchange(server.port(), http::verb::get, "/dashboard.css").first, 200);
  for (const char* hostile : {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "/index.html/../../etc/passwd",
                              "//etc/passwd", "/CMakeLists.txt"}) {
    EXPECT_EQ(exchange(server.port(), http::verb::get, hostile).first, 404) << hostile;
  }
  EXPECT_EQ(exchange(server.port(), http::verb::get, "/api/state").first, 204);  // nothing published yet
  EXPECT_EQ(exchange(server.port(), http::verb::delete_, "/").first, 405);
}

TEST(DashboardServer, ControlNeedsTheTokenAndAnActionAndSaysWhatTheRunAnswered) {
  std::vector<std::string> actions;
  DashboardServer server(test_options(), [&](const std::string& action) {
    if (action == "fly") throw ConfigError("dashboard", "action", "'fly' is not an action");
    actions.push_back(action);
    return std::string(R"({"result": "ok"})");
  });
  const auto port = server.port();
  const std::string pause = R"({"action": "pause"})";
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", pause).first, 401);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", pause, "Bearer wrong").first, 401);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", "not json", "Bearer secret-token").first, 400);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": 3})", "Bearer secret-token").first, 400);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", pause, "Bearer secret-token"),
            (std::pair<int, std::string>{200, R"({"result": "ok"})"}));
  const auto refused = exchange(port, http::verb::post, "/api/control", R"({"action": "fly"})", "Bearer secret-token");
  EXPECT_EQ(refused.first, 409);
  EXPECT_NE(refused.second.find("'fly' is not an action"), std::string::npos);
  EXPECT_EQ(exchange(port, http::verb::get, "/api/control").first, 405);
  EXPECT_EQ(actions, (std::vector<std::string>{"pause"}));
}

TEST(DashboardServer, AMistypedControlActionIsRefusedNamingItsLineColumnAndField) {
  DashboardServer server(test_options(), [](const std::string&) { return std::string(R"({"result": "ok"})"); });
  EXPECT_EQ(exchange(server.port(), http::verb::post, "/api/control", "{\n  \"action\": 3\n}", "Bearer secret-token"),
            (std::pair<int, std::string>{400, R"({"error":"request body:2:13: field 'action': expected a string, got 3"})"}));
  EXPECT_EQ(control_action(R"({"action": "pause", "from": "the page"})"), "pause");
}

TEST(DashboardServer, WithoutAControlHandlerThePageIsReadOnly) {
  DashboardServer server(test_options());
  EXPECT_EQ(exchange(server.port(), http::verb::post, "/api/control", R"({"action": "stop"})", "Bearer secret-token").first,
            403);
}

TEST(DashboardServer, AWebSocketGetsTheHelloTheHistoryThenEverySnapshot) {
  DashboardServer server(test_options());
  server.set_hello(R"({"type": "run"})");
  server.publish([] { return std::string(R"({"type": "ticks", "n": 1})"); });
  // The published message is in the history before the client connects.
  for (int i = 0; i < 200 && exchange(server.port(), http::verb::get, "/api/state").first != 200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  net::io_context io;
  websocket::stream<tcp::socket> ws(io);
  ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), server.port()));
  ws.handshake("127.0.0.1:" + std::to_string(server.port()), "/ws");
  const auto next = [&] {
    beast::flat_buffer buffer;
    ws.read(buffer);
    return beast::buffers_to_string(buffer.data());
  };
  EXPECT_EQ(next(), R"({"type": "run"})");
  EXPECT_EQ(next(), R"({"type": "ticks", "n": 1})");
  server.publish([] { return std::string(R"({"type": "ticks", "n": 2})"); });
  EXPECT_EQ(next(), R"({"type": "ticks", "n": 2})");
  EXPECT_EQ(exchange(server.port(), http::verb::get, "/api/state").second, R"({"type": "ticks", "n": 2})");
}

TEST(DashboardServer, AWebSocketFromAForeignOriginIsRefused) {
  DashboardServer server(test_options());
  const std::string upgrade = "GET /ws HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(server.port()) +
                              "\r\nConnection: Upgrade\r\nUpgrade: websocket\r\nSec-WebSocket-Version: 13\r\n"
                              "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n";
  EXPECT_EQ(raw_exchange(server.port(), upgrade + "Origin: http://evil.example\r\n\r\n"), "HTTP/1.1 403 Forbidden");
  // The page's own origin, as the browser reached it, is let in.
  EXPECT_EQ(raw_exchange(server.port(), upgrade + "Origin: http://127.0.0.1:" + std::to_string(server.port()) + "\r\n\r\n"),
            "HTTP/1.1 101 Switching Protocols");
}

TEST(DashboardServer, MalformedOversizedAndHalfOpenRequestsAreRefusedAndItGoesOnServing) {
  DashboardOptions options = test_options();
  options.max_connections = 32;
  options.request_timeout = std::chrono::milliseconds(300);
  DashboardServer server(options);
  const auto port = server.port();
  EXPECT_EQ(raw_exchange(port, "GARBAGE\r\n\r\n"), "HTTP/1.1 400 Bad Request");
  EXPECT_EQ(raw_exchange(port, "GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'a') + "\r\n\r\n"),
            "HTTP/1.1 431 Request Header Fields Too Large");
  EXPECT_EQ(raw_exchange(port, "POST /api/control HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n" +
                                   std::string(100000, 'a')),
            "HTTP/1.1 413 Payload Too Large");
  // Hundreds of connections that never send a request: those over the limit are closed at once, the others
  // when their request time runs out; then the server still answers.
  net::io_context io;
  std::vector<tcp::socket> idle;
  for (int i = 0; i < 400; ++i) {  // well inside the usual 1024 descriptors, with the server's in this process
    idle.emplace_back(io);
    beast::error_code error;
    idle.back().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), port), error);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_EQ(exchange(port, http::verb::get, "/").first, 200);
  EXPECT_GT(server.dropped(), 0u);
}

TEST(DashboardServer, AClientThatDoesNotReadLosesFramesAndTheFeederNeverWaits) {
  DashboardOptions options = test_options();
  options.max_queued = 8;
  DashboardServer server(options);
  net::io_context io;
  websocket::stream<tcp::socket> ws(io);
  ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), server.port()));
  ws.handshake("127.0.0.1:" + std::to_string(server.port()), "/ws");
  for (int i = 0; i < 200 && server.clients() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(server.clients(), 1u);
  const std::string big(256 * 1024, 'x');  // far more than the socket buffers hold, never read
  for (int i = 0; i < 400; ++i) server.publish([&big] { return big; });
  for (int i = 0; i < 400 && server.dropped() == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_GT(server.dropped(), 0u);
  EXPECT_EQ(exchange(server.port(), http::verb::get, "/").first, 200);  // and it still serves
}

TEST(DashboardServer, ListenAddressesAreCheckedAndNamed) {
  EXPECT_EQ(parse_listen_address("8080"), (std::pair<std::string, std::uint16_t>{"127.0.0.1", 8080}));
  EXPECT_EQ(parse_listen_address("0.0.0.0:80"), (std::pair<std::string, std::uint16_t>{"0.0.0.0", 80}));
  EXPECT_EQ(parse_listen_address("[::1]:9000"), (std::pair<std::string, std::uint16_t>{"::1", 9000}));
  for (const char* bad : {"", "99999", "host:80", "1.2.3.4:", "[::1]80", "80x"}) {
    EXPECT_THROW(parse_listen_address(bad), ConfigError) << bad;
  }
  DashboardServer first(test_options());
  DashboardOptions same = test_options();
  same.port = first.port();
  try {
    DashboardServer second(same);
    ADD_FAILURE() << "bound twice";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())), std::string::npos)
        << e.what();
  }
}

// ---- a learn run on the dashboard, end to end ---------------------------------------------------------------

// A program the test started; killed at the end of the test if it is still running (a failed assertion
// must not leave a run going).
struct Child {
  pid_t pid = -1;
  fs::path out;

  Child() = default;
  Child(Child&& other) noexcept : pid(std::exchange(other.pid, -1)), out(std::move(other.out)) {}
  Child& operator=(Child&&) = delete;
  ~Child() {
    if (pid <= 0) return;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  // Waits for it to end; its wait status.
  int wait() {
    int status = 0;
    ::waitpid(std::exchange(pid, -1), &status, 0);
    return status;
  }
};

// Starts `binary` `args` with its output in DIR.log.
Child start_program(const std::string& binary, const fs::path& dir, const std::string& args) {
  Child c;
  c.out = dir.string() + ".log";
  const std::string command = "exec " + binary + " " + args + " > " + c.out.string() + " 2>&1";
  c.pid = ::fork();
  if (c.pid == 0) {
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return c;
}

Child start_learn(const fs::path& dir, const std::string& args) { return start_program(GANGLION_HEXAPOD_BINARY, dir, args); }

std::uint16_t port_from_log(const fs::path& log) {
  for (int i = 0; i < 3000; ++i) {
    const std::string text = slurp(log);
    const auto at = text.find("dashboard: http://127.0.0.1:");
    if (at != std::string::npos && text.find('/', at + 28) != std::string::npos) {
      return static_cast<std::uint16_t>(std::stoi(text.substr(at + 28)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

// GET /api/state until `done` holds for it (at most 30 s); the last state read.
nlohmann::json state_when(std::uint16_t port, const std::function<bool(const nlohmann::json&)>& done) {
  nlohmann::json state;
  for (int i = 0; i < 3000; ++i) {
    const auto [status, body] = exchange(port, http::verb::get, "/api/state");
    if (status == 200) {
      state = nlohmann::json::parse(body);
      if (done(state)) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return state;
}

// The run's control token as an Authorization header value.
std::string bearer(const fs::path& dir) {
  std::string token = slurp(dir / "dashboard_token");
  if (!token.empty()) token.pop_back();  // the newline
  return "Bearer " + token;
}

TEST(HexapodDashboard, ALearnRunShowsItsTicksAndStopsSafelyOnlyWithTheToken) {
  const fs::path dir = hexapod::test_support::fresh_dir("dashboard", "learn");
  Child child = start_learn(dir, "learn --body paper --seed 3 --ticks 100000000 --checkpoint-every 1000000 --quiet "
                                 "--serve 127.0.0.1:0 --out " + dir.string());
  const std::uint16_t port = port_from_log(child.out);
  ASSERT_NE(port, 0) << slurp(child.out);
  const nlohmann::json state = state_when(port, [](const nlohmann::json&) { return true; });
  ASSERT_TRUE(state.is_object());
  EXPECT_EQ(state.at("type"), "ticks");
  EXPECT_EQ(state.at("state"), "running");
  EXPECT_EQ(state.at("weights").at("values").size(), 8u);
  EXPECT_TRUE(state.at("energy").contains("loihi"));
  ASSERT_FALSE(state.at("ticks").empty());
  EXPECT_EQ(state.at("ticks")[0].size(), 10u);
  EXPECT_EQ(exchange(port, http::verb::get, "/api/camera.jpg").first, 204);  // the paper body has no camera
  const std::string stop = R"({"action": "stop"})";
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", stop).first, 401);
  EXPECT_EQ(fs::status(dir / "dashboard_token").permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", stop, bearer(dir)).first, 200);
  const int status = child.wait();
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143) << slurp(child.out);
  const auto folder_status = nlohmann::json::parse(slurp(dir / "status.json"));
  EXPECT_EQ(folder_status.at("state"), "stopped");
  EXPECT_EQ(folder_status.at("stop"), "received SIGTERM");
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
}

TEST(HexapodDashboard, ALearnRunPausesAndCheckpointsAtATickBoundaryOnRequest) {
  const fs::path dir = hexapod::test_support::fresh_dir("dashboard", "pause");
  Child child = start_learn(dir, "learn --body paper --seed 3 --ticks 100000000 --checkpoint-every 100000000 --quiet "
                                 "--serve 127.0.0.1:0 --out " + dir.string());
  const std::uint16_t port = port_from_log(child.out);
  ASSERT_NE(port, 0) << slurp(child.out);
  const std::string token = bearer(dir);
  ASSERT_EQ(state_when(port, [](const nlohmann::json& s) { return s.at("state") == "running"; }).at("state"), "running");
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));  // none due before tick 100 000 000
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "pause"})", token).first, 200);
  nlohmann::json state = state_when(port, [](const nlohmann::json& s) { return s.at("state") == "paused"; });
  ASSERT_EQ(state.at("state"), "paused");
  const Tick paused_at = state.at("ticks").back().at(0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(state_when(port, [](const nlohmann::json&) { return true; }).at("ticks").back().at(0), paused_at);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "checkpoint"})", token).first, 200);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "resume"})", token).first, 200);
  for (int i = 0; i < 3000 && !fs::exists(dir / "checkpoint.bin"); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));  // written at the first boundary after the resume
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "stop"})", token).first, 200);
  EXPECT_EQ(WEXITSTATUS(child.wait()), 143);
}

#if GANGLION_HAVE_MUJOCO
// A body with a camera (here MuJoCo's pose camera, 160 × 120) shows it as a JPEG 160 pixels wide.
TEST(HexapodDashboard, AMujocoRunShowsItsCameraAsASmallJpeg) {
  const fs::path dir = hexapod::test_support::fresh_dir("dashboard", "camera");
  Child child = start_learn(dir, "learn --body mujoco-fast --seed 3 --ticks 100000 --quiet --serve 127.0.0.1:0 --out " +
                                     dir.string());
  const std::uint16_t port = port_from_log(child.out);
  ASSERT_NE(port, 0) << slurp(child.out);
  std::string jpeg;
  for (int i = 0; i < 3000 && jpeg.empty(); ++i) {
    const auto [status, body] = exchange(port, http::verb::get, "/api/camera.jpg?1");
    if (status == 200) jpeg = body;
    if (jpeg.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_FALSE(jpeg.empty()) << slurp(child.out);
  const cv::Mat image = cv::imdecode(std::vector<unsigned char>(jpeg.begin(), jpeg.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 160);
  EXPECT_EQ(image.rows, 120);
  ::kill(child.pid, SIGTERM);
  EXPECT_EQ(WEXITSTATUS(child.wait()), 143);
}

TEST(HexapodDashboard, AMujocoRunIsBitIdenticalWithItsCameraTappedOrNot) {
  const fs::path plain = hexapod::test_support::fresh_dir("dashboard", "camera-plain");
  const fs::path served = hexapod::test_support::fresh_dir("dashboard", "camera-served");
  const std::string args = "learn --body mujoco-fast --rule improved --seed 5 --ticks 150 --quiet --out ";
  ASSERT_EQ(hexapod::test_support::run_binary(args + plain.string()), 0);
  ASSERT_EQ(hexapod::test_support::run_binary(args + served.string() + " --serve 127.0.0.1:0"), 0);
  for (const char* file : {"ticks.csv", "spikes.csv", "summary.json", "weights/final.csv"}) {
    EXPECT_EQ(slurp(plain / file), slurp(served / file)) << file;
  }
}
#endif

TEST(HexapodDashboard, ARunIsBitIdenticalWithOrWithoutTheDashboard) {
  const fs::path plain = hexapod::test_support::fresh_dir("dashboard", "plain");
  const fs::path served = hexapod::test_support::fresh_dir("dashboard", "served");
  const std::string args = "learn --body quasistatic --rule improved --seed 5 --ticks 600 --quiet --out ";
  ASSERT_EQ(hexapod::test_support::run_binary(args + plain.string()), 0);
  ASSERT_EQ(hexapod::test_support::run_binary(args + served.string() + " --serve 127.0.0.1:0"), 0);
  for (const char* file : {"ticks.csv", "spikes.csv", "summary.json", "energy.json", "weights/final.csv"}) {
    EXPECT_EQ(slurp(plain / file), slurp(served / file)) << file;
  }
}

TEST(HexapodDashboard, ServeFlagsThatCannotApplyAreUsageErrors) {
  EXPECT_EQ(hexapod::test_support::run_binary("learn --body paper --serve 99999"), 2);
  EXPECT_EQ(hexapod::test_support::run_binary("learn --body paper --serve nohost:80"), 2);
  EXPECT_EQ(hexapod::test_support::run_binary("walk --body mujoco-fast --gait tripod --serve 8080"), 2);
  EXPECT_EQ(hexapod::test_support::run_binary("serve"), 2);
  EXPECT_EQ(hexapod::test_support::run_binary("sweep --body paper --seeds 1 --lr 0.1 --rule paper --serve 8080"), 2);
}

TEST(HexapodDashboard, ServeReplaysARunFolderReadOnly) {
  const fs::path dir = hexapod::test_support::fresh_dir("dashboard", "replay");
  ASSERT_EQ(hexapod::test_support::run_binary("learn --body paper --seed 3 --ticks 300 --quiet --out " + dir.string()), 0);
  Child child = start_learn(dir.string() + "-serve", "serve " + dir.string() + " --serve 127.0.0.1:0");
  const std::uint16_t port = port_from_log(child.out);
  ASSERT_NE(port, 0) << slurp(child.out);
  const nlohmann::json state = state_when(port, [](const nlohmann::json&) { return true; });
  ASSERT_TRUE(state.is_object());
  EXPECT_EQ(state.at("ticks").size(), 300u);
  EXPECT_EQ(state.at("ticks")[299][0], 299);
  EXPECT_EQ(state.at("state"), "finished");
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "stop"})", "Bearer x").first, 403);
  ::kill(child.pid, SIGTERM);
  const int status = child.wait();
  EXPECT_EQ(WEXITSTATUS(status), 143);
}

// ---- ganglion-run --serve ----------------------------------------------------------------------------------

const std::string kCircuit = std::string(GANGLION_SOURCE_DIR) + "/examples/circuits/cuba_small.yaml";

int run_circuit(const std::string& args) {
  const std::string command = std::string(GANGLION_RUN_BINARY) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}


TEST(CircuitDashboard, ACircuitRunShowsItsRasterAndLedgerPausesAndStopsOnlyWithTheToken) {
  const fs::path dir = hexapod::test_support::fresh_dir("dashboard", "circuit");
  Child child = start_program(GANGLION_RUN_BINARY, dir,
                              kCircuit + " --ticks 100000000 --seed 3 --quiet --serve 127.0.0.1:0 --out " + dir.string());
  const std::uint16_t port = port_from_log(child.out);
  ASSERT_NE(port, 0) << slurp(child.out);
  const auto [page_status, page] = exchange(port, http::verb::get, "/");
  EXPECT_EQ(page_status, 200);
  EXPECT_NE(page.find("<script src=\"circuit.js\"></script>"), std::string::npos);
  nlohmann::json state = state_when(port, [](const nlohmann::json& s) { return !s.at("spikes").empty(); });
  ASSERT_TRUE(state.is_object());
  EXPECT_EQ(state.at("type"), "spikes");
  EXPECT_EQ(state.at("state"), "running");
  ASSERT_FALSE(state.at("spikes").empty());
  EXPECT_EQ(state.at("spikes").size() % 3, 0u);  // tick, raster, neuron
  EXPECT_EQ(state.at("spikes")[1], 0);           // the one recorded group: exc
  EXPECT_GT(state.at("energy").at("counts").at("spikes").get<std::uint64_t>(), 0u);
  std::vector<std::string> profiles;
  for (const auto& p : state.at("energy").at("profiles")) profiles.push_back(p.at("profile"));
  EXPECT_EQ(profiles, (std::vector<std::string>{"loihi", "truenorth", "spinnaker"}));

  const std::string pause = R"({"action": "pause"})";
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", pause).first, 401);
  const std::string token = bearer(dir);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "checkpoint"})", token).first, 409);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", pause, token).first, 200);
  state = state_when(port, [](const nlohmann::json& s) { return s.at("state") == "paused"; });
  ASSERT_EQ(state.at("state"), "paused");
  const Tick paused_at = state.at("tick");
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(state_when(port, [](const nlohmann::json&) { return true; }).at("tick"), paused_at);  // no tick ran
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "resume"})", token).first, 200);
  state = state_when(port, [&](const nlohmann::json& s) { return s.at("tick").get<Tick>() > paused_at; });
  EXPECT_GT(state.at("tick").get<Tick>(), paused_at);
  EXPECT_EQ(exchange(port, http::verb::post, "/api/control", R"({"action": "stop"})", token).first, 200);
  const int status = child.wait();
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 143) << slurp(child.out);
  const auto config = nlohmann::json::parse(slurp(dir / "config.json"));
  EXPECT_EQ(config.at("run").at("stopped_by"), "SIGTERM");
  EXPECT_TRUE(fs::exists(dir / "exc_spikes.csv"));
}

TEST(CircuitDashboard, ACircuitRunIsBitIdenticalWithOrWithoutTheDashboard) {
  const fs::path plain = hexapod::test_support::fresh_dir("dashboard", "circuit-plain");
  const fs::path served = hexapod::test_support::fresh_dir("dashboard", "circuit-served");
  const std::string args = kCircuit + " --ticks 2000 --seed 4 --threads 2 --quiet --force --out ";
  ASSERT_EQ(run_circuit(args + plain.string()), 0);
  ASSERT_EQ(run_circuit(args + served.string() + " --serve 127.0.0.1:0"), 0);
  for (const char* file : {"exc_spikes.csv", "energy.json"}) EXPECT_EQ(slurp(plain / file), slurp(served / file)) << file;
  EXPECT_FALSE(slurp(plain / "exc_spikes.csv").empty());
}

TEST(CircuitDashboard, ABadListenAddressIsAUsageError) {
  const fs::path dir = hexapod::test_support::fresh_dir("dashboard", "circuit-bad");
  EXPECT_EQ(run_circuit(kCircuit + " --ticks 10 --force --serve 99999 --out " + dir.string()), 2);
  EXPECT_EQ(run_circuit(kCircuit + " --ticks 10 --force --serve nohost:80 --out " + dir.string()), 2);
  EXPECT_FALSE(fs::exists(dir / "config.json"));  // refused before the run folder was touched
}

}  // namespace
}  // namespace ganglion::apps::dashboard
