#include "host-tools/dashboard/dashboard_server.hpp"

#include <httplib.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "host-tools/dashboard/test_choice.hpp"

namespace rths::host {
namespace {

// A stream sends at most this many records an event; the rest follow in the next ones.
constexpr std::size_t kMaxRecordsPerEvent = 16384;
// A stream sends the status at most this often (it changes with every pacing piece).
constexpr std::chrono::milliseconds kStatusInterval(100);
// A stream with nothing to send writes an SSE comment this often. A page that went away is
// found only by a write that fails (the library's writability check is a select(), which a
// socket the peer closed passes): without it, the stream of a run that sends nothing (loaded
// and never started) held its worker and one of the stream slots for ever.
constexpr std::chrono::milliseconds kHeartbeatInterval(1000);

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void reply(httplib::Response& response, int status, const nlohmann::json& body) {
  response.status = status;
  response.set_content(body.dump(), "application/json");
}

void refuse(httplib::Response& response, int status, const std::string& why) { reply(response, status, {{"error", why}}); }

// The request's JSON body, or a refusal already written to `response` (and nullopt-like null).
bool json_body(const httplib::Request& request, httplib::Response& response, nlohmann::json& body) {
  const std::string type = request.get_header_value("Content-Type");
  if (type.compare(0, 16, "application/json") != 0) {
    refuse(response, 415, "the body must be JSON (Content-Type: application/json)");
    return false;
  }
  body = nlohmann::json::parse(request.body, nullptr, false);
  if (body.is_discarded()) {
    refuse(response, 400, "the body is not valid JSON");
    return false;
  }
  return true;
}

nlohmann::json errors_json(const std::vector<FieldError>& errors) {
  nlohmann::json list = nlohmann::json::array();
  for (const FieldError& error : errors)
    list.push_back({{"page_field", error.page_field}, {"field", error.field}, {"message", error.message}});
  return list;
}

void append_number(std::string& out, double value) {
  char text[32];
  const int length = std::snprintf(text, sizeof text, "%.7g", value);
  if (value != value || value - value != 0) {
    out += "null";  // JSON has no NaN or infinity
  } else {
    out.append(text, static_cast<std::size_t>(length));
  }
}

// One "records" event: records [first, last) as columns.
std::string records_event(const DashboardRun& run, std::size_t first, std::size_t last) {
  std::string out;
  out.reserve((last - first) * 80 + 128);
  out += "event: records\ndata: {\"first\":" + std::to_string(first);
  const auto column = [&](const char* name, auto value) {
    out += ",\"";
    out += name;
    out += "\":[";
    for (std::size_t k = first; k < last; ++k) {
      if (k != first) out += ',';
      append_number(out, value(run.record(k)));
    }
    out += ']';
  };
  column("xr", [](const StreamRecord& r) { return r.reference; });
  column("xd", [](const StreamRecord& r) { return r.desired; });
  column("xm", [](const StreamRecord& r) { return r.measured; });
  column("f", [](const StreamRecord& r) { return r.force; });
  column("xc", [](const StreamRecord& r) { return r.command; });
  column("s", [](const StreamRecord& r) { return double(r.safety_state); });
  // Every storey at the event's last tick only: the drawing shows the newest state, and a column
  // per storey would multiply the stream for a picture that redraws a few times a second.
  if (run.storeys() > 0 && last > first) {
    out += ",\"storeys\":[";
    for (int j = 0; j < run.storeys(); ++j) {
      if (j) out += ',';
      append_number(out, run.storey_displacement(last - 1, j));
    }
    out += ']';
  }
  out += "}\n\n";
  return out;
}

struct StreamCursor {
  std::size_t next = 0;
  std::uint64_t version = ~std::uint64_t(0);
  std::chrono::steady_clock::time_point last_status{};
  std::chrono::steady_clock::time_point last_write{};
  bool greeted = false;
  bool ended = false;
};

}  // namespace

DashboardServer::DashboardServer(DashboardSettings settings)
    : settings_(std::move(settings)), folders_(settings_.allowed_folders), server_(std::make_unique<httplib::Server>()) {
  const std::string& page = settings_.page_directory;
  const std::string uplot = settings_.vendor_directory + "/uplot/dist/";
  static_files_["/"] = {"text/html; charset=utf-8", read_file(page + "/index.html")};
  static_files_["/dashboard.js"] = {"text/javascript; charset=utf-8", read_file(page + "/dashboard.js")};
  static_files_["/structure.js"] = {"text/javascript; charset=utf-8", read_file(page + "/structure.js")};
  static_files_["/node.js"] = {"text/javascript; charset=utf-8", read_file(page + "/node.js")};
  static_files_["/dashboard.css"] = {"text/css; charset=utf-8", read_file(page + "/dashboard.css")};
  try {
    static_files_["/vendor/uPlot.iife.min.js"] = {"text/javascript; charset=utf-8", read_file(uplot + "uPlot.iife.min.js")};
    static_files_["/vendor/uPlot.min.css"] = {"text/css; charset=utf-8", read_file(uplot + "uPlot.min.css")};
  } catch (const std::exception& error) {
    throw std::runtime_error(std::string(error.what()) +
                             ": uPlot is installed by host-tools/setup-debian.sh (npm ci in host-tools/dashboard)");
  }
  if (!settings_.node_interface.empty()) {
    CanArguments arguments;
    arguments.interface = settings_.node_interface;
    node_.watch(resolve_can_options(arguments));
  }
  add_routes();
}

DashboardServer::~DashboardServer() {
  stop();
  node_.stop();
  std::lock_guard<std::mutex> lock(run_mutex_);
  run_.reset();
}

int DashboardServer::bind() {
  // Every connection holds a worker (a stream holds one for as long as it runs): enough of them
  // for the streams allowed and a browser's parallel requests.
  const std::size_t workers = static_cast<std::size_t>(settings_.max_streams) + 8;
  server_->new_task_queue = [workers] { return new httplib::ThreadPool(workers); };
  server_->set_payload_max_length(settings_.max_body_bytes);
  server_->set_keep_alive_timeout(2);
  server_->set_read_timeout(5);
  server_->set_write_timeout(5);
  port_ = settings_.port == 0 ? server_->bind_to_any_port(settings_.bind)
                              : (server_->bind_to_port(settings_.bind, settings_.port) ? settings_.port : -1);
  if (port_ <= 0)
    throw std::runtime_error("cannot listen on " + settings_.bind + ":" + std::to_string(settings_.port));
  return port_;
}

void DashboardServer::serve() {
  serving_ = true;
  if (!stopping_) server_->listen_after_bind();
  serving_ = false;
}

void DashboardServer::stop() {
  stopping_ = true;
  // The library's stop() acts only once the listening loop runs: a stop() that comes while
  // serve() is on its way there is repeated until serve() returns.
  while (serving_) {
    server_->stop();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  server_->stop();
}

std::shared_ptr<DashboardRun> DashboardServer::current_run() const {
  std::lock_guard<std::mutex> lock(run_mutex_);
  return run_;
}

void DashboardServer::add_routes() {
  httplib::Server& server = *server_;
  using httplib::Request;
  using httplib::Response;

  // Only requests addressed to this server by its own name: a page of another site that
  // rebinds its DNS name to 127.0.0.1 sends its own name as the Host.
  server.set_pre_routing_handler([this](const Request& request, Response& response) {
    const std::string host = request.get_header_value("Host");
    const std::string port = ":" + std::to_string(port_);
    const bool loopback = settings_.bind == "127.0.0.1" || settings_.bind == "localhost" || settings_.bind == "::1";
    const bool own = host == settings_.bind + port || host == "127.0.0.1" + port || host == "localhost" + port ||
                     host == "[::1]" + port;
    if (loopback && !own) {
      refuse(response, 403, "the Host header must name this server (127.0.0.1" + port + " or localhost" + port + ")");
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  server.set_error_handler([](const Request& request, Response& response) {
    if (!response.body.empty()) return;
    if (response.status == 404) {
      refuse(response, 404, "no such route: " + request.method + " " + request.path);
    } else if (response.status == 413) {
      refuse(response, 413, "the body is longer than the limit");
    } else {
      refuse(response, response.status, "request refused");
    }
  });
  server.set_exception_handler([](const Request&, Response& response, std::exception_ptr error) {
    try {
      std::rethrow_exception(error);
    } catch (const std::exception& e) {
      refuse(response, 500, e.what());
    } catch (...) {
      refuse(response, 500, "internal error");
    }
  });

  for (const auto& file : static_files_) {
    const std::string& route = file.first;
    server.Get(route, [this, route](const Request&, Response& response) {
      const auto& entry = static_files_.at(route);
      response.set_header("Cache-Control", "no-cache");
      response.set_content(entry.second, entry.first.c_str());
    });
  }

  server.Get("/api/files", [this](const Request&, Response& response) {
    nlohmann::json files = {{"test", nlohmann::json::array()}, {"rig", nlohmann::json::array()},
                            {"design", nlohmann::json::array()}};
    for (const ListedFile& file : folders_.list()) files[file.kind].push_back(file.path);
    reply(response, 200, files);
  });

  // Reads a choice; on success `accepted` holds the setup. Writes the refusal otherwise.
  const auto read_choice = [this](const Request& request, Response& response, ChoiceResult& accepted) {
    nlohmann::json body;
    if (!json_body(request, response, body)) return false;
    try {
      accepted = read_test_choice(body, folders_);
    } catch (const PathRefused& error) {
      refuse(response, 403, error.what());
      return false;
    } catch (const std::invalid_argument& error) {
      refuse(response, 400, error.what());
      return false;
    }
    if (!accepted.setup) {
      reply(response, 422, {{"ok", false}, {"errors", errors_json(accepted.errors)}});
      return false;
    }
    return true;
  };

  server.Post("/api/validate", [read_choice](const Request& request, Response& response) {
    ChoiceResult choice;
    if (!read_choice(request, response, choice)) return;
    reply(response, 200, {{"ok", true}, {"fields", choice.fields}});
  });

  server.Post("/api/run", [this, read_choice](const Request& request, Response& response) {
    ChoiceResult choice;
    if (!read_choice(request, response, choice)) return;
    std::lock_guard<std::mutex> lock(run_mutex_);
    const std::uint64_t id = next_run_id_++;
    try {
      // The previous run (if any) stops here; its streams end.
      run_.reset();
      run_ = std::make_shared<DashboardRun>(std::move(choice.setup),
                                            settings_.out_directory + "/run-" + std::to_string(id), id);
    } catch (const std::runtime_error& error) {
      reply(response, 422, {{"ok", false}, {"errors", {{{"page_field", "test"}, {"field", ""}, {"message", error.what()}}}}});
      return;
    }
    reply(response, 200, {{"ok", true}, {"run", id}, {"fields", choice.fields}, {"status", run_->status()}});
  });

  const auto control = [this](void (*act)(DashboardRun&, const nlohmann::json&)) {
    return [this, act](const Request& request, Response& response) {
      nlohmann::json body = nlohmann::json::object();
      if (!request.body.empty() && !json_body(request, response, body)) return;
      const std::shared_ptr<DashboardRun> run = current_run();
      if (!run) return refuse(response, 409, "no run is loaded (POST /api/run first)");
      try {
        act(*run, body);
      } catch (const std::invalid_argument& error) {
        return refuse(response, 400, error.what());
      }
      reply(response, 202, {{"ok", true}, {"run", run->id()}});
    };
  };
  server.Post("/api/run/start", control([](DashboardRun& run, const nlohmann::json&) { run.start(); }));
  server.Post("/api/run/hold", control([](DashboardRun& run, const nlohmann::json&) { run.hold(); }));
  server.Post("/api/run/reset", control([](DashboardRun& run, const nlohmann::json&) { run.reset(); }));
  server.Post("/api/run/estop", control([](DashboardRun& run, const nlohmann::json&) { run.emergency_stop(true); }));
  server.Post("/api/run/release-estop", control([](DashboardRun& run, const nlohmann::json&) { run.emergency_stop(false); }));
  server.Post("/api/run/speed", control([](DashboardRun& run, const nlohmann::json& body) {
    if (!body.is_object() || !body.contains("speed") || !body["speed"].is_number())
      throw std::invalid_argument("give {\"speed\": N}: N times real time, 0 for as fast as the host goes");
    const double speed = body["speed"].get<double>();
    if (!(speed >= 0 && speed <= 10000)) throw std::invalid_argument("speed must be 0 to 10000");
    run.set_speed(speed);
  }));

  server.Get("/api/run/status", [this](const Request&, Response& response) {
    const std::shared_ptr<DashboardRun> run = current_run();
    if (!run) return refuse(response, 409, "no run is loaded");
    reply(response, 200, run->status());
  });

  // Files of the run's end: only the ones it wrote, by name, never a path from the request.
  // A request naming its run (`?run=N`, as the page's report links do) is refused with 410 once
  // another run has replaced it: a plot of the wrong run is never shown as this one's.
  const auto run_file = [this](const Request& request, Response& response, const std::string& name, const char* type) {
    const std::shared_ptr<DashboardRun> run = current_run();
    if (!run) return refuse(response, 409, "no run is loaded");
    if (request.has_param("run") && request.get_param_value("run") != std::to_string(run->id()))
      return refuse(response, 410, "run " + request.get_param_value("run") + " is no longer the current run");
    if (!run->outputs_done()) return refuse(response, 409, "the run has not ended yet");
    try {
      response.set_content(read_file(run->out_directory() + "/" + name), type);
    } catch (const std::exception&) {
      refuse(response, 404, "the run wrote no " + name);
    }
  };
  server.Get("/api/run/history.csv", [run_file](const Request& request, Response& response) {
    response.set_header("Content-Disposition", "attachment; filename=\"history.csv\"");
    run_file(request, response, "history.csv", "text/csv");
  });
  server.Get("/api/run/summary.json", [run_file](const Request& request, Response& response) {
    run_file(request, response, "summary.json", "application/json");
  });
  server.Get(R"(/api/run/plot/([a-z_]+)\.png)", [this, run_file](const Request& request, Response& response) {
    const std::string name = std::string(request.matches[1]) + ".png";
    const std::shared_ptr<DashboardRun> run = current_run();
    if (run && run->outputs_done()) {
      const nlohmann::json plots = run->status()["outputs"]["plots"];
      if (std::find(plots.begin(), plots.end(), name) == plots.end()) return refuse(response, 404, "no plot " + name);
    }
    run_file(request, response, name, "image/png");
  });

  // The calibration node over CAN (node_watcher.hpp): watch one, stop, and its newest state.
  server.Post("/api/node/watch", [this](const Request& request, Response& response) {
    nlohmann::json body;
    if (!json_body(request, response, body)) return;
    const auto refused = [&response](const char* page_field, const std::string& message) {
      reply(response, 422, {{"ok", false}, {"errors", {{{"page_field", page_field}, {"field", page_field}, {"message", message}}}}});
    };
    if (!body.is_object() || !body.contains("iface") || !body["iface"].is_string())
      return refused("node-iface", "iface: a CAN interface name is required (e.g. can0 or vcan0)");
    const std::string iface = body["iface"];
    // A Linux interface name: 1 to 15 characters (IFNAMSIZ), no '/' or spaces.
    const bool name_ok = !iface.empty() && iface.size() <= 15 &&
                         iface.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_.-") ==
                             std::string::npos;
    if (!name_ok) return refused("node-iface", "iface '" + iface + "': not an interface name (1 to 15 of A-Z a-z 0-9 _ . -)");
    CanArguments arguments;
    arguments.interface = iface;
    for (const char* key : {"command_id", "response_id"}) {
      if (!body.contains(key)) continue;
      if (!body[key].is_string()) return refused("node-iface", std::string(key) + ": must be a string such as \"0x7F0\"");
      (std::string(key) == "command_id" ? arguments.command_id : arguments.response_id) = body[key];
    }
    try {
      node_.watch(resolve_can_options(arguments));
    } catch (const std::invalid_argument& error) {
      return refused("node-iface", error.what());
    }
    reply(response, 202, node_.state());
  });
  server.Post("/api/node/stop", [this](const Request&, Response& response) {
    node_.stop();
    reply(response, 202, node_.state());
  });
  server.Get("/api/node/status", [this](const Request&, Response& response) { reply(response, 200, node_.state()); });

  server.Get("/api/run/stream", [this](const Request& request, Response& response) {
    const std::shared_ptr<DashboardRun> run = current_run();
    if (!run) return refuse(response, 409, "no run is loaded");
    if (request.has_param("run") && request.get_param_value("run") != std::to_string(run->id()))
      return refuse(response, 410, "run " + request.get_param_value("run") + " is no longer the current run");
    if (streams_.fetch_add(1) >= settings_.max_streams) {
      streams_.fetch_sub(1);
      return refuse(response, 503, "too many streams open (" + std::to_string(settings_.max_streams) + ")");
    }
    response.set_header("Cache-Control", "no-cache");
    auto cursor = std::make_shared<StreamCursor>();
    response.set_chunked_content_provider(
        "text/event-stream",
        [this, run, cursor](std::size_t, httplib::DataSink& sink) {
          if (stopping_) return false;
          std::string out;
          // A run replaced by a newer one (POST /api/run) streams no more: its page has moved
          // on to the new run's stream, or has gone. The stream ends, which releases its slot,
          // its worker and the old run (whose thread this shared_ptr keeps alive).
          if (current_run() != run) {
            out = "event: replaced\ndata: {}\n\n";
            cursor->ended = true;
            sink.write(out.data(), out.size());
            sink.done();
            return true;
          }
          if (!cursor->greeted) {
            out += "retry: 1000\n\n";
            cursor->greeted = true;
          } else {
            run->wait_for_news(cursor->next, cursor->version, std::chrono::milliseconds(100));
          }
          const std::size_t published = run->published();
          if (published > cursor->next) {
            const std::size_t last = std::min(published, cursor->next + kMaxRecordsPerEvent);
            out += records_event(*run, cursor->next, last);
            cursor->next = last;
          }
          const auto now = std::chrono::steady_clock::now();
          const bool done = run->outputs_done() && cursor->next == run->published();
          const std::uint64_t version = run->status_version();
          if (version != cursor->version && (done || now - cursor->last_status >= kStatusInterval)) {
            out += "event: status\ndata: " + run->status().dump() + "\n\n";
            cursor->version = version;
            cursor->last_status = now;
          }
          if (done && cursor->version == run->status_version()) {
            out += "event: end\ndata: {}\n\n";
            cursor->ended = true;
          }
          if (out.empty() && now - cursor->last_write >= kHeartbeatInterval) out = ": still here\n\n";
          if (!out.empty()) {
            if (!sink.write(out.data(), out.size())) return false;
            cursor->last_write = now;
          }
          if (cursor->ended) sink.done();
          return true;
        },
        [this](bool) { streams_.fetch_sub(1); });
  });
}

}  // namespace rths::host
