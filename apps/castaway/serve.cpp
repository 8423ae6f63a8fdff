// castaway serve (serve.hpp): a LiveSearch flown on its own thread at the chosen speed, behind an
// HTTP service (cpp-httplib, Debian's libcpp-httplib-dev) that serves the console's page, pushes
// every change as server-sent events and takes the operator's inputs.
//
// Why cpp-httplib and server-sent events: the page needs a stream from the server and sends
// little (an input now and then), which SSE over plain HTTP carries with the browser's own
// reconnection (EventSource), while inputs are ordinary POSTs that get an HTTP status each. A
// WebSocket would add a second protocol for no gain here; cpp-httplib is one small, maintained
// library in Debian 12 with the server, static files, chunked streaming and payload limits this
// needs, where Boost.Beast would need an asynchronous server written by hand. Each watching page
// holds one of the pool's threads while it is open: the pool is sized for kMaxWatchers.
#include "serve.hpp"

#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <deque>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "castaway/console/live_search.hpp"
#include "castaway/report/output.hpp"
#include "castaway/scenario/scenario.hpp"
#include "cli.hpp"

namespace castaway::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using clock_type = std::chrono::steady_clock;

constexpr std::size_t kMaxWatchers = 120;   // pages watching at once (threads of the pool)
constexpr double kInputsPerSecond = 200.0;  // the rate of inputs taken, over every sender
constexpr double kStateInterval = 0.1;      // [s] between state events, at most
constexpr double kBeliefInterval = 0.5;     // [s] between belief events, at most
constexpr double kBeliefAfterInput = 0.1;   // [s] after an input applied
constexpr std::size_t kEventsKept = 256;    // for a watcher that falls behind
constexpr int kMaxStepsPerRequest = 10000;

std::atomic<bool> stop_serving{false};
extern "C" void on_serve_signal(int) { stop_serving = true; }

double seconds_since(clock_type::time_point t) {
  return std::chrono::duration<double>(clock_type::now() - t).count();
}

//! The events pushed to every watching page: the newest of each kind first to a page that
//! joins, then everything after.
class Hub {
 public:
  struct Event {
    std::uint64_t seq;
    std::shared_ptr<const std::string> text;  // "event: ...\ndata: ...\n\n"
  };
  void publish(const std::string& name, const std::string& data) {
    auto text = std::make_shared<const std::string>("event: " + name + "\ndata: " + data + "\n\n");
    {
      std::lock_guard lock(mutex_);
      events_.push_back({++seq_, text});
      if (events_.size() > kEventsKept) events_.pop_front();
      if (name == "state") latest_state_ = text;
      if (name == "belief") latest_belief_ = text;
    }
    changed_.notify_all();
  }
  //! The newest state and belief, and the sequence number after which a new watcher reads on.
  std::pair<std::vector<std::shared_ptr<const std::string>>, std::uint64_t> join() {
    std::lock_guard lock(mutex_);
    std::vector<std::shared_ptr<const std::string>> first;
    if (latest_state_) first.push_back(latest_state_);
    if (latest_belief_) first.push_back(latest_belief_);
    return {first, seq_};
  }
  //! The events after `seq`, waiting up to `wait` for one; empty on a timeout or when stopping;
  //! nothing (nullopt) for a watcher that fell behind what is kept, whose stream then ends: its
  //! page reconnects and reads the history again, so that no input event is lost unseen.
  std::optional<std::vector<Event>> after(std::uint64_t seq, std::chrono::milliseconds wait) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, wait, [&] { return stopping_ || seq_ > seq; });
    std::vector<Event> out;
    for (const Event& e : events_)
      if (e.seq > seq) out.push_back(e);
    if (!out.empty() && out.front().seq > seq + 1) return std::nullopt;
    return out;
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
  }
  bool stopping() {
    std::lock_guard lock(mutex_);
    return stopping_;
  }
  std::atomic<int> watchers{0};

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Event> events_;
  std::uint64_t seq_ = 0;
  bool stopping_ = false;
  std::shared_ptr<const std::string> latest_state_, latest_belief_;
};

//! The mission clock: the next scan is due dt / speed of wall time after the one before, from
//! the last change of speed; paused, scans fly only on request.
struct Clock {
  double speed = 1.0;
  bool paused = false;
  int requested_steps = 0;
  clock_type::time_point anchor = clock_type::now();
  int anchor_step = 0;
  //! When scan k is due.
  [[nodiscard]] clock_type::time_point due(int k, double dt) const {
    return anchor + std::chrono::duration_cast<clock_type::duration>(
                        std::chrono::duration<double>((k - anchor_step) * dt / speed));
  }
};

//! How the live loop kept up: per step, when its computation finished against the wall time at
//! which the aircraft reach the end of the step (the scan is due).
struct KeepingUp {
  long long steps = 0;       // flown on the clock (not on request)
  long long late = 0;        // finished after their scan was due
  double worst_share = 0.0;  // the largest computation time over the step's wall period
  double total_compute = 0.0;
  long long plans = 0;
  json late_steps = json::array();  // the first kMaxLateSteps late: [step, computation time [s]]
  //! Per plan after the first: how long before the aircraft reach the end of their previous plan
  //! (the wall time its last step's scan is due) the new plan was ready [s]; negative: after.
  long long replans = 0, replans_after_end = 0;
  double least_margin = std::numeric_limits<double>::infinity();
  static constexpr std::size_t kMaxLateSteps = 20;
  [[nodiscard]] json view() const {
    return {{"steps", steps},
            {"late", late},
            {"late_steps", late_steps},
            {"worst_share_of_step", worst_share},
            {"mean_compute_s", steps > 0 ? total_compute / static_cast<double>(steps) : 0.0},
            {"plans", plans},
            {"replans", replans},
            {"replans_after_previous_plan_end", replans_after_end},
            {"least_replan_margin_s", std::isfinite(least_margin) ? json(least_margin) : json(nullptr)}};
  }
};

class Service {
 public:
  Service(LiveSearch search, const ServeOptions& options) : search_(std::move(search)) {
    clock_.speed = options.speed > 0.0 ? options.speed : 1.0;
    clock_.paused = options.speed == 0.0;
    clock_.anchor_step = search_.step();
    scenario_text_ = search_.scenario_view().dump();
    publish_state();
    hub_.publish("belief", LiveSearch::belief_view(search_.belief_frame()).dump());
    belief_at_ = clock_type::now();
  }

  void run_mission() {
    const double dt = search_.scenario().dt;
    {
      std::lock_guard lock(mutex_);
      clock_.anchor = clock_type::now();  // the clock starts with the service
    }
    while (!stop_serving) {
      std::unique_lock lock(mutex_);
      // Inputs due now are applied as soon as they are taken, even while the clock waits: the
      // same as applying them at the boundary just before the next step.
      if (search_.pending() > 0) {
        const auto applied = search_.apply_due();
        for (const AcceptedInput* input : applied)
          hub_.publish("input", LiveSearch::input_record(*input).dump());
        if (!applied.empty()) state_dirty_ = belief_dirty_ = input_applied_ = true;
      }
      bool flew = false, on_request = false;
      const auto due_start = clock_.due(search_.step(), dt);
      if (!search_.done() &&
          (clock_.requested_steps > 0 || (!clock_.paused && clock_type::now() >= due_start))) {
        on_request = clock_.requested_steps > 0;
        fly(on_request, dt);
        flew = true;
      }
      if (search_.done() && !ended_) {
        ended_ = true;
        publish_state();
        hub_.publish("end", json{{"step", search_.step()}, {"keeping_up", keeping_up_.view()}}.dump());
      }
      // What the pages hear: the state at most every kStateInterval, the map at most every
      // kBeliefInterval (kBeliefAfterInput after an input), and both at once on request or at the
      // end. The map's view (34 ms on a 400 x 400 grid) is made outside the lock, from a copy.
      const bool now_all = on_request || search_.done();
      if (state_dirty_ && (now_all || seconds_since(state_at_) >= kStateInterval)) publish_state();
      std::optional<LiveSearch::BeliefFrame> frame;
      const double belief_wait = input_applied_ ? kBeliefAfterInput : kBeliefInterval;
      if (belief_dirty_ && (now_all || seconds_since(belief_at_) >= belief_wait)) {
        frame = search_.belief_frame();
        belief_dirty_ = input_applied_ = false;
        belief_at_ = clock_type::now();
      }
      const bool keep = search_.keep_due();
      if (keep && !frame) frame = search_.belief_frame();
      // When to look again: the next scan's due time, or a publication that waits.
      auto wake = clock_type::now() + std::chrono::milliseconds(200);
      if (!clock_.paused && !search_.done()) wake = std::min(wake, clock_.due(search_.step(), dt));
      if (state_dirty_) wake = std::min(wake, state_at_ + seconds(kStateInterval));
      if (belief_dirty_)
        wake = std::min(wake, belief_at_ + seconds(input_applied_ ? kBeliefAfterInput : kBeliefInterval));
      lock.unlock();
      if (frame) {
        auto view = std::make_shared<const json>(LiveSearch::belief_view(*frame));
        hub_.publish("belief", view->dump());
        if (keep) {
          lock.lock();
          search_.keep(frame->step, std::move(view));
          lock.unlock();
        }
      }
      if (!flew) {
        lock.lock();
        if (search_.pending() == 0 && clock_.requested_steps == 0 && !stop_serving)
          wake_.wait_until(lock, wake);
      }
    }
  }

  void stop() {
    hub_.stop();
    wake_.notify_all();
  }

  void routes(httplib::Server& server) {
    server.Get("/api/scenario", [this](const httplib::Request&, httplib::Response& res) {
      json view = json::parse(scenario_text_);
      std::lock_guard lock(mutex_);
      view["speed"] = clock_.speed;
      view["searchers"] = json::array();
      for (const auto& s : search_.mission().problem().searchers) view["searchers"].push_back(s.name);
      res.set_content(view.dump(), "application/json");
    });
    server.Get("/api/state", [this](const httplib::Request&, httplib::Response& res) {
      std::lock_guard lock(mutex_);
      res.set_content(state_locked().dump(), "application/json");
    });
    server.Get("/api/history", [this](const httplib::Request&, httplib::Response& res) {
      std::lock_guard lock(mutex_);
      res.set_content(search_.history_view().dump(), "application/json");
    });
    server.Get("/api/belief", [this](const httplib::Request& req, httplib::Response& res) {
      std::optional<int> step;
      if (req.has_param("step")) {
        const std::string text = req.get_param_value("step");
        try {
          std::size_t used = 0;
          step = std::stoi(text, &used);
          if (used != text.size() || *step < 0) throw std::invalid_argument(text);
        } catch (const std::exception&) {
          return fail(res, 400, "step", "must be a whole number of scans >= 0 (got \"" + text + "\")");
        }
      }
      const std::string encoding = req.has_param("encoding") ? req.get_param_value("encoding") : "u16";
      if (encoding != "u16" && encoding != "f64")
        return fail(res, 400, "encoding", "must be u16 or f64 (got \"" + encoding + "\")");
      std::unique_lock lock(mutex_);
      if (step)
        if (const auto kept = search_.kept_view(*step)) {
          lock.unlock();
          return res.set_content(kept->dump(), "application/json");
        }
      const LiveSearch::BeliefFrame frame = search_.belief_frame();
      lock.unlock();
      res.set_content(LiveSearch::belief_view(frame, encoding == "f64").dump(), "application/json");
    });
    server.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
      if (hub_.watchers >= static_cast<int>(kMaxWatchers) - 10)
        return fail(res, 503, "", "too many pages watch this search already");
      res.set_header("Cache-Control", "no-cache");
      res.set_header("X-Accel-Buffering", "no");
      auto joined =
          std::make_shared<std::pair<std::vector<std::shared_ptr<const std::string>>, std::uint64_t>>(
              hub_.join());
      ++hub_.watchers;
      res.set_chunked_content_provider(
          "text/event-stream",
          [this, joined, first = true](std::size_t, httplib::DataSink& sink) mutable {
            if (first) {
              first = false;
              const std::string hello = "retry: 1000\n\n";
              if (!sink.write(hello.data(), hello.size())) return false;
              for (const auto& text : joined->first)
                if (!sink.write(text->data(), text->size())) return false;
              return true;
            }
            const auto events = hub_.after(joined->second, std::chrono::milliseconds(15000));
            if (hub_.stopping() || !events) {
              sink.done();
              return true;
            }
            if (events->empty()) {
              const std::string ping = ": alive\n\n";
              return sink.write(ping.data(), ping.size());
            }
            for (const auto& e : *events) {
              if (!sink.write(e.text->data(), e.text->size())) return false;
              joined->second = std::max(joined->second, e.seq);
            }
            return true;
          },
          [this](bool) { --hub_.watchers; });
    });
    server.Post("/api/inputs",
                [this](const httplib::Request& req, httplib::Response& res) { take_input(req, res); });
    server.Post("/api/control",
                [this](const httplib::Request& req, httplib::Response& res) { control(req, res); });
    server.Get(R"(/api/routes/([^/]+)\.(plan|waypoints))", [this](const httplib::Request& req,
                                                                  httplib::Response& res) {
      const std::string name = req.matches[1], kind = req.matches[2];
      download(res, kind == "plan" ? "application/json" : "text/plain",
               "route_" + output_name(name) + "." + kind,
               [&] { return kind == "plan" ? search_.route_plan(name) : search_.route_waypoints(name); });
    });
    server.Get(R"(/api/outputs/(search\.geojson|search\.kml|belief\.nc))",
               [this](const httplib::Request& req, httplib::Response& res) {
                 const std::string file = req.matches[1];
                 const std::string type = file.ends_with(".geojson") ? "application/geo+json"
                                          : file.ends_with(".kml")   ? "application/vnd.google-earth.kml+xml"
                                                                     : "application/x-netcdf";
                 download(res, type, file, [&] {
                   return file.ends_with(".geojson") ? search_.search_geojson()
                          : file.ends_with(".kml")   ? search_.search_kml()
                                                     : search_.belief_netcdf();
                 });
               });
  }

  [[nodiscard]] json keeping_up() {
    std::lock_guard lock(mutex_);
    json view = keeping_up_.view();
    view["speed"] = clock_.speed;
    view["step"] = search_.step();
    view["inputs"] = search_.inputs().size();
    return view;
  }

  static void fail(httplib::Response& res, int status, const std::string& field,
                   const std::string& constraint) {
    const std::string error = field.empty() ? constraint : field + ": " + constraint;
    res.status = status;
    res.set_content(json{{"error", error}, {"field", field}, {"constraint", constraint}}.dump(),
                    "application/json");
  }

 private:
  json state_locked() const {
    json view = search_.state_view();
    view["speed"] = clock_.speed;
    view["paused"] = clock_.paused;
    return view;
  }
  static clock_type::duration seconds(double s) {
    return std::chrono::duration_cast<clock_type::duration>(std::chrono::duration<double>(s));
  }
  void publish_state() {
    hub_.publish("state", state_locked().dump());
    state_at_ = clock_type::now();
    state_dirty_ = false;
  }
  //! Flies the next step (the lock held), on the clock or on request, and notes how it kept up.
  void fly(bool on_request, double dt) {
    const auto started = clock_type::now();
    const int plans_before = search_.mission().result().plans;
    const auto applied = search_.fly_step();
    const double compute = seconds_since(started);
    for (const AcceptedInput* input : applied) hub_.publish("input", LiveSearch::input_record(*input).dump());
    if (!applied.empty()) input_applied_ = true;
    state_dirty_ = belief_dirty_ = true;
    const int plans = search_.mission().result().plans - plans_before;
    const int previous_end = previous_plan_end_;
    if (plans > 0) previous_plan_end_ = search_.plan_step() + search_.plan_steps();
    if (on_request) {
      --clock_.requested_steps;
      clock_.anchor = clock_type::now();
      clock_.anchor_step = search_.step();
      return;
    }
    ++keeping_up_.steps;
    keeping_up_.total_compute += compute;
    keeping_up_.plans += plans;
    if (plans > 0 && previous_end >= 0) {
      const double margin =
          std::chrono::duration<double>(clock_.due(previous_end, dt) - clock_type::now()).count();
      ++keeping_up_.replans;
      if (margin < 0.0) ++keeping_up_.replans_after_end;
      keeping_up_.least_margin = std::min(keeping_up_.least_margin, margin);
    }
    keeping_up_.worst_share = std::max(keeping_up_.worst_share, compute / (dt / clock_.speed));
    if (clock_type::now() > clock_.due(search_.step(), dt)) {
      ++keeping_up_.late;
      if (keeping_up_.late_steps.size() < KeepingUp::kMaxLateSteps)
        keeping_up_.late_steps.push_back(json::array({search_.step(), compute}));
    }
  }

  //! A token bucket over every sender: kInputsPerSecond, in bursts of as many.
  bool within_rate() {
    const auto now = clock_type::now();
    tokens_ = std::min(kInputsPerSecond,
                       tokens_ + kInputsPerSecond * std::chrono::duration<double>(now - filled_).count());
    filled_ = now;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

  void take_input(const httplib::Request& req, httplib::Response& res) {
    std::unique_lock lock(mutex_);
    if (!within_rate())
      return fail(res, 429, "",
                  "more than " + std::to_string(static_cast<int>(kInputsPerSecond)) +
                      " inputs a second: this one was not taken; send it again");
    try {
      const AcceptedInput& input = search_.accept(req.body);
      const json record = LiveSearch::input_record(input);
      res.status = 202;
      res.set_content(json{{"id", input.id},
                           {"kind", to_string(input.input.kind)},
                           {"apply_at_step", input.apply_at_step},
                           {"time", input.apply_at_step * search_.scenario().dt}}
                          .dump(),
                      "application/json");
      lock.unlock();
      hub_.publish("input", record.dump());
      wake_.notify_all();
    } catch (const ScenarioError& e) {
      fail(res, 400, e.key(), e.constraint());
    } catch (const std::length_error& e) {
      fail(res, 429, "", e.what());
    } catch (const std::out_of_range& e) {
      fail(res, 409, "", e.what());
    } catch (const std::runtime_error& e) {  // the log could not be written: the input was not taken
      fail(res, 500, "", e.what());
    }
  }

  void control(const httplib::Request& req, httplib::Response& res) {
    json body;
    try {
      body = json::parse(req.body);
    } catch (const json::parse_error& e) {
      return fail(res, 400, "", std::string("is not JSON: ") + e.what());
    }
    if (!body.is_object()) return fail(res, 400, "", "must be a JSON object {\"speed\": ...}");
    std::optional<double> speed;
    std::optional<bool> paused;
    std::optional<int> steps;
    for (const auto& [key, value] : body.items()) {
      if (key == "speed") {
        if (!value.is_number() ||
            !(value.get<double>() >= 0.0 && value.get<double>() <= ServeOptions::kMaxSpeed))
          return fail(res, 400, "speed", "must be a number in [0, 1000] (times real time; 0 pauses)");
        speed = value.get<double>();
      } else if (key == "paused") {
        if (!value.is_boolean()) return fail(res, 400, "paused", "must be true or false");
        paused = value.get<bool>();
      } else if (key == "step") {
        if (!value.is_number_integer() || value.get<long long>() < 1 ||
            value.get<long long>() > kMaxStepsPerRequest)
          return fail(res, 400, "step", "must be a whole number of steps in [1, 10000]");
        steps = value.get<int>();
      } else {
        return fail(res, 400, key, "unknown field (allowed: speed, paused, step)");
      }
    }
    std::lock_guard lock(mutex_);
    if (speed) {
      if (*speed == 0.0) {
        clock_.paused = true;
      } else {
        clock_.speed = *speed;
        clock_.paused = false;
      }
    }
    if (paused) clock_.paused = *paused;
    if (steps) clock_.requested_steps += *steps;
    clock_.anchor = clock_type::now();
    clock_.anchor_step = search_.step();
    res.set_content(state_locked().dump(), "application/json");
    wake_.notify_all();
  }

  template <class Make>
  void download(httplib::Response& res, const std::string& type, const std::string& file, Make&& make) {
    std::lock_guard lock(mutex_);
    try {
      res.set_content(make(), type);
      res.set_header("Content-Disposition", "attachment; filename=\"" + file + "\"");
    } catch (const std::invalid_argument& e) {
      fail(res, 404, "", e.what());
    } catch (const std::exception& e) {
      fail(res, 500, "", e.what());
    }
  }

  LiveSearch search_;
  std::string scenario_text_;
  std::mutex mutex_;  // the search, the clock, the rate and the figures
  std::condition_variable wake_;
  Clock clock_;
  KeepingUp keeping_up_;
  Hub hub_;
  bool ended_ = false;
  int previous_plan_end_ = -1;  // the last step the current plan commands (-1: none yet)
  bool state_dirty_ = false, belief_dirty_ = false, input_applied_ = false;
  double tokens_ = kInputsPerSecond;
  clock_type::time_point filled_ = clock_type::now();
  clock_type::time_point state_at_{}, belief_at_{};
};

bool loopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost" || host == "::1"; }

//! The page's folder: the option's, else beside the tool as installed (../share/castaway/console),
//! else where the build put it.
fs::path console_folder(const ServeOptions& options) {
  if (!options.console.empty()) return options.console;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "castaway" / "console";
    if (fs::exists(installed / "index.html")) return installed;
  }
#ifdef CASTAWAY_CONSOLE_BUILD_DIR
  return CASTAWAY_CONSOLE_BUILD_DIR;
#else
  return {};
#endif
}

}  // namespace

int serve(const ServeOptions& options) {
  const auto refuse = [](const std::string& message) {
    std::cerr << "castaway serve: error: " << printable(message) << '\n';
    return kRefused;
  };
  if (!loopback(options.host) && !options.allow_remote)
    return refuse(
        "--host " + options.host +
        ": the console listens on the loopback interface (127.0.0.1) unless --allow-remote is given");
  if (!(options.speed >= 0.0 && options.speed <= ServeOptions::kMaxSpeed))
    return refuse("--speed: must be in [0, 1000] times real time (0: step on request)");
  std::optional<LiveSearch> search;
  fs::path log_path;
  try {
    Scenario scenario = options.scenario.empty() ? paper_scenario() : load_scenario_file(options.scenario);
    const fs::path out =
        !options.out.empty() ? options.out : fs::path("out") / (output_name(scenario.name) + "-live");
    log_path = out / "inputs.jsonl";
    const bool exists = fs::exists(log_path);
    if (exists && !options.resume)
      return refuse(log_path.string() +
                    " holds a search already: pass --resume to go on with it, or give another --out");
    if (!exists && options.resume) return refuse(log_path.string() + ": no log to resume from");
    LiveOptions live_options;
    live_options.keep_inline = false;  // the service makes the maps it keeps outside its lock
    if (options.resume) {
      const InputLog::Contents contents = InputLog::read(log_path);
      if (!options.quiet)
        std::cout << "castaway serve: replaying " << contents.inputs.size() << " inputs and "
                  << contents.clock << " steps from " << log_path.string() << std::endl;
      search.emplace(LiveSearch::replay(scenario, contents, live_options,
                                        std::make_unique<InputLog>(log_path, scenario, true)));
    } else {
      // The scenario is prepared (and refused) before the folder or the log is touched.
      search.emplace(std::move(scenario), live_options);
      std::error_code ec;
      fs::create_directories(out, ec);
      if (ec) return refuse(out.string() + ": cannot make the output folder: " + ec.message());
      search->log_to(std::make_unique<InputLog>(log_path, search->scenario(), false));
    }
  } catch (const ScenarioError& e) {
    return refuse(e.what());
  } catch (const std::invalid_argument& e) {
    return refuse(e.what());
  } catch (const std::runtime_error& e) {
    return refuse(e.what());
  }

  Service service(std::move(*search), options);
  httplib::Server server;
  server.new_task_queue = [] { return new httplib::ThreadPool(kMaxWatchers + 8); };
  server.set_payload_max_length(OperatorInput::kMaxBytes);
  server.set_keep_alive_max_count(1000);
  // Small answers go at once, not after the client's delayed acknowledgement (about 40 ms).
  server.set_tcp_nodelay(true);
  server.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string what = res.status == 413
                                 ? "the request is larger than 64 KiB: an input is a small JSON object"
                             : res.status == 404 ? "no such page or resource: " + req.path
                                                 : "the request cannot be served";
    Service::fail(res, res.status, "", what);
  });
  // Another site's page must not drive the search through the browser of whoever runs it: a
  // request for another host is refused (DNS rebinding) unless the service listens beyond the
  // loopback interface, and a POST must be JSON (which a cross-site form cannot send without the
  // browser asking first) from this origin, when the browser names one.
  const bool check_host = loopback(options.host);
  int bound_port = 0;
  server.set_pre_routing_handler([&, check_host](const httplib::Request& req, httplib::Response& res) {
    const std::string host = req.get_header_value("Host");
    const std::string port = ":" + std::to_string(bound_port);
    if (check_host) {
      bool ours = false;
      for (const char* name : {"127.0.0.1", "localhost", "[::1]"})
        ours = ours || host == name || host == std::string(name) + port;
      if (!ours) {
        Service::fail(res, 403, "Host",
                      "\"" + host + "\" is not this service (it answers to 127.0.0.1" + port + ")");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    if (req.method == "POST") {
      const std::string type = req.get_header_value("Content-Type");
      if (!type.starts_with("application/json")) {
        Service::fail(res, 415, "Content-Type", "must be application/json (got \"" + type + "\")");
        return httplib::Server::HandlerResponse::Handled;
      }
      const std::string origin = req.get_header_value("Origin");
      if (!origin.empty() && origin != "http://" + host) {
        Service::fail(res, 403, "Origin", "\"" + origin + "\" may not send inputs to this search");
        return httplib::Server::HandlerResponse::Handled;
      }
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  service.routes(server);
  const fs::path console = console_folder(options);
  if (!console.empty() && fs::exists(console / "index.html")) {
    server.set_mount_point("/", console.string());
  } else {
    server.Get("/", [console](const httplib::Request&, httplib::Response& res) {
      res.set_content("<!doctype html><title>castaway serve</title><p>The console's page was not built (" +
                          console.string() + "): run <code>make setup</code>. The interface at /api/ works.",
                      "text/html");
    });
  }
  const int port = options.port == 0 ? server.bind_to_any_port(options.host)
                                     : (server.bind_to_port(options.host, options.port) ? options.port : -1);
  if (port < 0)
    return refuse("cannot listen on " + options.host + ":" + std::to_string(options.port) + " (in use?)");
  bound_port = port;
  if (!loopback(options.host))
    std::cerr << "castaway serve: warning: listening on " << options.host
              << ", beyond this machine: anyone who reaches it can change the search\n";

  stop_serving = false;
  std::signal(SIGINT, on_serve_signal);
  std::signal(SIGTERM, on_serve_signal);
  std::signal(SIGPIPE, SIG_IGN);
  std::thread mission([&] { service.run_mission(); });
  std::thread watcher([&] {
    while (!stop_serving) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    service.stop();
    server.stop();
  });
  std::cout << "castaway serve: listening on http://" << (options.host == "::1" ? "[::1]" : options.host)
            << ":" << port << "/  (log: " << log_path.string() << ")" << std::endl;
  const bool listened = server.listen_after_bind();
  stop_serving = true;
  watcher.join();
  mission.join();
  const json figures = service.keeping_up();
  if (!options.quiet) std::cout << "castaway serve: stopped; " << figures.dump() << std::endl;
  return listened ? kSuccess : kRunFailure;
}

}  // namespace castaway::cli
