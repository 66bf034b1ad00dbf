#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <sstream>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "host-tools/config/test_file.hpp"
#include "host-tools/dashboard/dashboard_server.hpp"
#include "host-tools/run/rths_test_run.hpp"
// After the project headers: httplib brings <resolv.h>, whose `_res` macro breaks Eigen's
// headers (a parameter name there) when they come later.
#include <httplib.h>

// The dashboard's server over real HTTP on 127.0.0.1: what a page may ask works, and bad or
// hostile requests are refused with a status and a JSON reason, never a crash or a file
// outside the allowed folders.
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kExamples = std::string(RTHS_SOURCE_DIR) + "/examples";

class DashboardServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::path(RTHS_TEST_OUT_DIR) / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(scratch_);
    fs::create_directories(scratch_ / "allowed");
    rths::host::DashboardSettings settings;
    settings.port = 0;
    settings.allowed_folders = {kExamples, (scratch_ / "allowed").string()};
    settings.page_directory = RTHS_DASHBOARD_PAGE_DIR;
    settings.vendor_directory = RTHS_DASHBOARD_VENDOR_DIR;
    settings.out_directory = (scratch_ / "results").string();
    settings.max_body_bytes = 4096;
    settings.max_streams = 2;
    server_ = std::make_unique<rths::host::DashboardServer>(settings);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->serve(); });
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(20);
  }
  // SetUp may have thrown before the server or its thread existed (the npm packages missing:
  // the server refuses to start, naming them); the test has failed then, and must not crash here.
  void TearDown() override {
    if (server_) server_->stop();
    if (thread_.joinable()) thread_.join();
  }

  static json body_of(const httplib::Result& result) { return json::parse(result->body, nullptr, false); }
  httplib::Result post(const std::string& path, const json& body) {
    return client_->Post(path.c_str(), body.dump(), "application/json");
  }
  json thesis_choice() const { return {{"test", kExamples + "/tests/thesis-worst-case-5hz.json"}}; }

  fs::path scratch_;
  std::unique_ptr<rths::host::DashboardServer> server_;
  int port_ = 0;
  std::thread thread_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(DashboardServerTest, ListensOnLoopbackOnlyByDefault) {
  // /proc/net/tcp lists every listening IPv4 socket with its local address in hex.
  std::ifstream table("/proc/net/tcp");
  std::string line;
  char wanted[16];
  std::snprintf(wanted, sizeof wanted, ":%04X", port_);
  std::string local;
  while (std::getline(table, line)) {
    std::istringstream fields(line);
    std::string slot, address, remote, state;
    fields >> slot >> address >> remote >> state;
    if (state == "0A" && address.size() > 5 && address.substr(address.size() - 5) == wanted) local = address;
  }
  EXPECT_EQ(local, std::string("0100007F") + wanted);  // 127.0.0.1, little-endian
}

TEST_F(DashboardServerTest, ServesThePageAndUplotFromTheNpmInstall) {
  const auto page = client_->Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("/vendor/uPlot.iife.min.js"), std::string::npos);
  const auto uplot = client_->Get("/vendor/uPlot.iife.min.js");
  ASSERT_TRUE(uplot);
  EXPECT_EQ(uplot->status, 200);
  EXPECT_NE(uplot->body.find("uPlot"), std::string::npos);
}

TEST_F(DashboardServerTest, UnknownRoutesAreRefusedWithAReason) {
  for (const char* path : {"/nope", "/api/../etc/passwd", "/api/run/plot/../../x.png", "/vendor/uPlot.js", "/index.html",
                           "/api/files/../../etc/passwd"}) {
    const auto result = client_->Get(path);
    ASSERT_TRUE(result) << path;
    // 404, or 400 where the library refuses the path itself: never a file.
    EXPECT_TRUE(result->status == 404 || result->status == 400) << path << ": " << result->status;
    EXPECT_TRUE(body_of(result).contains("error")) << path;
  }
  const auto wrong_method = client_->Delete("/api/run");
  ASSERT_TRUE(wrong_method);
  EXPECT_GE(wrong_method->status, 400);
}

TEST_F(DashboardServerTest, OversizedBodiesAreRefused) {
  json big = thesis_choice();
  big["padding"] = std::string(10000, 'x');
  const auto result = post("/api/validate", big);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 413);
}

TEST_F(DashboardServerTest, MalformedJsonAndOtherContentTypesAreRefused) {
  const auto malformed = client_->Post("/api/validate", "{\"test\": ", "application/json");
  ASSERT_TRUE(malformed);
  EXPECT_EQ(malformed->status, 400);
  EXPECT_NE(body_of(malformed)["error"].get<std::string>().find("not valid JSON"), std::string::npos);
  const auto form = client_->Post("/api/validate", "test=x", "application/x-www-form-urlencoded");
  ASSERT_TRUE(form);
  EXPECT_EQ(form->status, 415);
  for (const json& shape : {json::array({1, 2}), json{{"test", 5}}, json{{"test", "x"}, {"unknown", 1}},
                            json{{"test", kExamples + "/tests/thesis-worst-case-5hz.json"}, {"edits", {{"rig.limits.max_force", 1}}}}}) {
    const auto result = post("/api/validate", shape);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, 400) << shape.dump();
  }
}

TEST_F(DashboardServerTest, PathsOutsideTheAllowedFoldersAreRefused) {
  std::ofstream(scratch_ / "outside.json") << "{}";
  fs::create_symlink(scratch_ / "outside.json", scratch_ / "allowed" / "link.json");
  const std::vector<std::string> refused = {
      "/etc/passwd", kExamples + "/../CMakeLists.txt", kExamples + "/tests/../../README.md",
      (scratch_ / "outside.json").string(), (scratch_ / "allowed" / "link.json").string(),
      kExamples + "/tests/../../../shared/spec/build-machine-facts.md", "examples/../../etc/shadow"};
  for (const std::string& path : refused) {
    const auto result = post("/api/validate", {{"test", path}});
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, 403) << path;
    EXPECT_NE(result->body.find("outside the allowed folders"), std::string::npos) << path << ": " << result->body;
  }
  // The same for the rig and design choices.
  for (const char* key : {"rig", "design"}) {
    json choice = thesis_choice();
    choice[key] = "/etc/hostname.json";
    const auto result = post("/api/validate", choice);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, 403) << key;
  }
}

TEST_F(DashboardServerTest, AForeignHostHeaderIsRefused) {
  const auto result = client_->Get("/api/files", {{"Host", "evil.example:" + std::to_string(port_)}});
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 403);
  const auto own = client_->Get("/api/files", {{"Host", "localhost:" + std::to_string(port_)}});
  ASSERT_TRUE(own);
  EXPECT_EQ(own->status, 200);
}

TEST_F(DashboardServerTest, ListsTheExamplesByKind) {
  const auto result = client_->Get("/api/files");
  ASSERT_TRUE(result);
  const json files = body_of(result);
  const auto has = [&files](const char* kind, const std::string& path) {
    for (const json& entry : files[kind])
      if (entry.get<std::string>() == path) return true;
    return false;
  };
  EXPECT_TRUE(has("test", kExamples + "/tests/thesis-worst-case-5hz.json"));
  EXPECT_TRUE(has("rig", kExamples + "/rigs/thesis-rig.json"));
  EXPECT_TRUE(has("design", kExamples + "/designs/thesis-hinf.json"));
  EXPECT_FALSE(has("test", kExamples + "/sweeps/test-matrix.json"));
}

TEST_F(DashboardServerTest, ABadFieldIsNamedBesideItsPageField) {
  json choice = thesis_choice();
  choice["edits"] = {{"structure.frequency_hz", -5}};
  auto result = post("/api/validate", choice);
  ASSERT_TRUE(result);
  EXPECT_EQ(result->status, 422);
  json answer = body_of(result);
  ASSERT_EQ(answer["errors"].size(), 1u);
  EXPECT_EQ(answer["errors"][0]["page_field"], "structure.frequency_hz");
  EXPECT_NE(answer["errors"][0]["message"].get<std::string>().find("/structure/frequency_hz"), std::string::npos);

  choice["edits"] = {{"rig.sensors.lvdt_noise_rms", "loud"}};
  result = post("/api/validate", choice);
  ASSERT_TRUE(result);
  answer = body_of(result);
  EXPECT_EQ(answer["errors"][0]["page_field"], "rig.sensors.lvdt_noise_rms");

  // A test file that names a missing field beside the test picker.
  std::ofstream(scratch_ / "allowed" / "bad.json") << R"({"name": "bad", "structur": {}})";
  result = post("/api/validate", {{"test", (scratch_ / "allowed" / "bad.json").string()}});
  ASSERT_TRUE(result);
  answer = body_of(result);
  EXPECT_EQ(answer["errors"][0]["page_field"], "test");
  EXPECT_NE(answer["errors"][0]["message"].get<std::string>().find("structur"), std::string::npos);
}

TEST_F(DashboardServerTest, EditsReachTheReaderAndComeBackAsRead) {
  json choice = thesis_choice();
  choice["edits"] = {{"structure.frequency_hz", 7.5}, {"ground_motion.scale", 0.05}, {"rig.sensors.lvdt_noise_rms", 2e-4},
                     {"controller", {{"strategy", "linear_inverse"}, {"alpha", 1.1}}}};
  const auto result = post("/api/validate", choice);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->status, 200) << result->body;
  const json fields = body_of(result)["fields"];
  EXPECT_DOUBLE_EQ(fields["w_hz"].get<double>(), 7.5);
  EXPECT_DOUBLE_EQ(fields["ground_motion.scale"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(fields["rig.sensors.lvdt_noise_rms"].get<double>(), 2e-4);
  EXPECT_DOUBLE_EQ(fields["rig.sensors.load_cell_noise_rms"].get<double>(), 0.2);  // the rig file's
  EXPECT_NE(fields["controller"].get<std::string>().find("linear_inverse"), std::string::npos);
}

TEST_F(DashboardServerTest, ControlsNeedARunAndStreamsAreLimited) {
  const auto early = client_->Post("/api/run/start", "", "application/json");
  ASSERT_TRUE(early);
  EXPECT_EQ(early->status, 409);
  auto loaded = post("/api/run", thesis_choice());
  ASSERT_TRUE(loaded);
  ASSERT_EQ(loaded->status, 200) << loaded->body;
  const auto bad_speed = post("/api/run/speed", {{"speed", -1}});
  ASSERT_TRUE(bad_speed);
  EXPECT_EQ(bad_speed->status, 400);
  // Two streams are allowed here; the third is refused while they are open.
  std::vector<std::thread> readers;
  std::atomic<int> opened{0};
  for (int i = 0; i < 2; ++i)
    readers.emplace_back([this, &opened] {
      httplib::Client reader("127.0.0.1", port_);
      reader.set_read_timeout(5);
      bool counted = false;
      reader.Get("/api/run/stream", [&opened, &counted](const char*, std::size_t) {
        if (!counted) ++opened;
        counted = true;
        return true;  // stays open until the server stops
      });
    });
  for (int wait = 0; wait < 200 && opened < 2; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_GE(opened.load(), 2);
  const auto third = client_->Get("/api/run/stream");
  ASSERT_TRUE(third);
  EXPECT_EQ(third->status, 503);
  server_->stop();
  for (std::thread& reader : readers) reader.join();
}

TEST_F(DashboardServerTest, ARunStreamsEveryTickAndEndsWithTheReportFiles) {
  json choice = thesis_choice();
  auto loaded = post("/api/run", choice);
  ASSERT_TRUE(loaded);
  ASSERT_EQ(loaded->status, 200) << loaded->body;
  const std::uint64_t ticks = body_of(loaded)["status"]["ticks"];
  ASSERT_EQ(post("/api/run/speed", {{"speed", 0}})->status, 202);
  ASSERT_EQ(client_->Post("/api/run/start", "", "application/json")->status, 202);
  // Read the stream to its end: every tick once, in order.
  std::string stream;
  httplib::Client reader("127.0.0.1", port_);
  reader.set_read_timeout(60);
  const auto result = reader.Get("/api/run/stream", [&stream](const char* data, std::size_t length) {
    stream.append(data, length);
    return true;
  });
  ASSERT_TRUE(result);
  std::size_t expected_first = 0, records = 0;
  bool ended = false;
  std::string last_status;
  std::istringstream events(stream);
  std::string line, event;
  while (std::getline(events, line)) {
    if (line.rfind("event: ", 0) == 0) event = line.substr(7);
    if (line.rfind("data: ", 0) != 0) continue;
    const json data = json::parse(line.substr(6));
    if (event == "records") {
      ASSERT_EQ(data["first"].get<std::size_t>(), expected_first);
      const std::size_t count = data["xd"].size();
      for (const char* column : {"xr", "xm", "f", "xc", "s"}) ASSERT_EQ(data[column].size(), count) << column;
      expected_first += count;
      records += count;
    } else if (event == "status") {
      last_status = line.substr(6);
    } else if (event == "end") {
      ended = true;
    }
  }
  EXPECT_TRUE(ended);
  EXPECT_EQ(records, ticks);
  const json status = json::parse(last_status);
  EXPECT_TRUE(status["finished"].get<bool>());
  EXPECT_EQ(status["outputs"]["plots"].size(), 4u);
  const auto csv = client_->Get("/api/run/history.csv");
  ASSERT_TRUE(csv);
  ASSERT_EQ(csv->status, 200);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv->body.begin(), csv->body.end(), '\n')), ticks + 1);
  const auto plot = client_->Get("/api/run/plot/displacement.png");
  ASSERT_TRUE(plot);
  EXPECT_EQ(plot->status, 200);
  EXPECT_EQ(plot->body.substr(1, 3), "PNG");
  EXPECT_EQ(client_->Get("/api/run/plot/passwd.png")->status, 404);
  // Nothing was pressed: the dashboard's run is `rths run`'s, bit for bit.
  const auto summary = client_->Get("/api/run/summary.json");
  ASSERT_TRUE(summary);
  const rths::host::TestSetup setup = rths::host::read_test_file(kExamples + "/tests/thesis-worst-case-5hz.json");
  const rths::host::TestOutcome outcome = rths::host::run_test(setup);
  char checksum[24];
  std::snprintf(checksum, sizeof checksum, "%016llx", static_cast<unsigned long long>(outcome.emulation.summary.checksum));
  EXPECT_EQ(body_of(summary)["history_checksum"], checksum);
  EXPECT_EQ(body_of(summary)["ticks_run"], outcome.emulation.ticks_run);
}

// A page that goes away sends nothing; the server finds out by writing. The stream of a run
// that has nothing to send (loaded, never started) used to hold its slot for ever, and after a
// few reloads every new stream was refused (docs/dashboard.md: the stream stopped after four runs).
TEST_F(DashboardServerTest, AStreamWhosePageWentAwayFreesItsSlot) {
  auto loaded = post("/api/run", thesis_choice());
  ASSERT_TRUE(loaded);
  ASSERT_EQ(loaded->status, 200) << loaded->body;
  // Both slots (max_streams = 2 here) taken by readers that hang up after the first bytes.
  for (int i = 0; i < 2; ++i) {
    httplib::Client reader("127.0.0.1", port_);
    int status = 0;
    reader.Get("/api/run/stream", [&status](const httplib::Response& response) {
      status = response.status;
      return true;
    }, [](const char*, std::size_t) { return false; });  // hang up
    ASSERT_EQ(status, 200);
  }
  // A new stream is accepted once the server has written to the closed ones (a heartbeat a
  // second; the wait gives a loaded machine ten).
  int status = 0;
  for (int attempt = 0; attempt < 100 && status != 200; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    httplib::Client reader("127.0.0.1", port_);
    reader.Get("/api/run/stream", [&status](const httplib::Response& response) {
      status = response.status;
      return response.status == 200;
    }, [](const char*, std::size_t) { return false; });
  }
  EXPECT_EQ(status, 200) << "the slots of the closed streams were never freed";
}

// Loading a new run ends the streams of the one it replaces (whose page has moved on), with an
// event that says so; before, such a stream stayed open and kept the old run alive.
TEST_F(DashboardServerTest, AReplacedRunsStreamEndsAndSaysSo) {
  auto first = post("/api/run", thesis_choice());
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  std::string stream;
  std::atomic<bool> opened{false}, returned{false};
  std::thread reader_thread([this, &stream, &opened, &returned] {
    httplib::Client reader("127.0.0.1", port_);
    reader.set_read_timeout(30);
    reader.Get("/api/run/stream", [&stream, &opened](const char* data, std::size_t length) {
      stream.append(data, length);
      opened = true;
      return true;
    });
    returned = true;
  });
  for (int wait = 0; wait < 1000 && !opened; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(opened.load());
  auto second = post("/api/run", thesis_choice());
  ASSERT_TRUE(second);
  ASSERT_EQ(second->status, 200) << second->body;
  for (int wait = 0; wait < 1000 && !returned; ++wait) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const bool ended = returned.load();
  if (!ended) server_->stop();  // so that the reader returns and the test can report
  reader_thread.join();
  EXPECT_TRUE(ended) << "the replaced run's stream stayed open";
  EXPECT_NE(stream.find("event: replaced"), std::string::npos) << stream;
}

// The report's files name their run (?run=N, as the page's links do): once another run is
// loaded, a request for the old run's plot or CSV is refused (410), never answered with the
// new run's file; an unnamed request still gets the current run's.
TEST_F(DashboardServerTest, AReportFileOfAReplacedRunIsRefused) {
  auto first = post("/api/run", thesis_choice());
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  const std::string run = std::to_string(body_of(first)["run"].get<std::uint64_t>());
  ASSERT_EQ(post("/api/run/speed", {{"speed", 0}})->status, 202);
  ASSERT_EQ(client_->Post("/api/run/start", "", "application/json")->status, 202);
  bool done = false;
  for (int wait = 0; wait < 1200 && !done; ++wait) {
    const auto status = client_->Get("/api/run/status");
    done = status && status->status == 200 && json::parse(status->body).contains("outputs");
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_TRUE(done) << "the run did not end within 120 s";
  EXPECT_EQ(client_->Get("/api/run/plot/displacement.png?run=" + run)->status, 200);
  EXPECT_EQ(client_->Get("/api/run/history.csv?run=" + run)->status, 200);
  auto second = post("/api/run", thesis_choice());
  ASSERT_TRUE(second);
  ASSERT_EQ(second->status, 200) << second->body;
  const std::string next = std::to_string(body_of(second)["run"].get<std::uint64_t>());
  ASSERT_NE(next, run);
  for (const std::string path : {"/api/run/plot/displacement.png", "/api/run/history.csv", "/api/run/summary.json"}) {
    const auto old = client_->Get(path + "?run=" + run);
    ASSERT_TRUE(old);
    EXPECT_EQ(old->status, 410) << path << ": " << old->body;
    EXPECT_NE(old->body.find("no longer the current run"), std::string::npos) << old->body;
    // The new run has not run: its files are not there yet.
    EXPECT_EQ(client_->Get(path + "?run=" + next)->status, 409) << path;
  }
}

// Watching a calibration node: a bad interface name or identifier is refused with the field
// named and nothing watched; an interface that does not exist is watched and its error shown
// (the CAN part itself runs in the UML session, scenario dashboard_node).
TEST_F(DashboardServerTest, NodeWatchRefusesBadInterfacesAndShowsWhyItCannotRead) {
  for (const json& bad : {json{{"iface", ""}}, json{{"iface", "../../etc"}}, json{{"iface", "can0; reboot"}},
                          json{{"iface", std::string(16, 'a')}}, json{{"iface", 7}}, json::object(),
                          json{{"iface", "vcan0"}, {"command_id", "0x800"}}, json{{"iface", "vcan0"}, {"response_id", 5}}}) {
    const auto result = post("/api/node/watch", bad);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, 422) << bad.dump() << " -> " << result->body;
    const json answer = body_of(result);
    ASSERT_TRUE(answer.contains("errors")) << result->body;
    EXPECT_EQ(answer["errors"][0]["page_field"], "node-iface");
    const std::string message = answer["errors"][0]["message"];
    EXPECT_TRUE(message.find("iface") != std::string::npos || message.find("command-id") != std::string::npos ||
                message.find("response_id") != std::string::npos)
        << message;
    EXPECT_FALSE(body_of(client_->Get("/api/node/status"))["watching"].get<bool>()) << "nothing is watched after " << bad.dump();
  }
  const auto watched = post("/api/node/watch", {{"iface", "rthsnone0"}});
  ASSERT_TRUE(watched);
  ASSERT_EQ(watched->status, 202) << watched->body;
  json state;
  for (int wait = 0; wait < 100; ++wait) {
    state = body_of(client_->Get("/api/node/status"));
    if (state["failures"].get<int>() > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_TRUE(state["watching"].get<bool>());
  EXPECT_FALSE(state["ok"].get<bool>());
  EXPECT_GE(state["failures"].get<int>(), 1);
  EXPECT_NE(state["error"].get<std::string>().find("rthsnone0"), std::string::npos) << state.dump();
  EXPECT_TRUE(state["node"].is_null());
  const auto stopped = post("/api/node/stop", json::object());
  ASSERT_TRUE(stopped);
  EXPECT_EQ(stopped->status, 202);
  EXPECT_FALSE(body_of(stopped)["watching"].get<bool>());
}

// Two pages (or a page and a script) asking to watch at once: one watcher at a time, never a
// second thread started over a running one (that would end the server with std::terminate).
TEST_F(DashboardServerTest, WatchRequestsAtOnceLeaveOneWatcher) {
  std::vector<std::thread> pages;
  std::atomic<int> accepted{0};
  for (int i = 0; i < 8; ++i)
    pages.emplace_back([this, &accepted, i] {
      httplib::Client page("127.0.0.1", port_);
      const std::string iface = "rthsnone" + std::to_string(i);
      const auto result = page.Post("/api/node/watch", json{{"iface", iface}}.dump(), "application/json");
      if (result && result->status == 202) ++accepted;
      page.Post("/api/node/stop", "{}", "application/json");
    });
  for (std::thread& page : pages) page.join();
  EXPECT_EQ(accepted.load(), 8);
  const auto status = client_->Get("/api/node/status");
  ASSERT_TRUE(status) << "the server is gone";
  EXPECT_EQ(status->status, 200);
}

}  // namespace
