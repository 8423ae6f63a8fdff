// A search run live (live_search.hpp): the mission stepped with the operator's inputs at their
// step boundaries, the log they are kept in, and the views the console reads.
#include "castaway/console/live_search.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "castaway/core/area.hpp"
#include "castaway/core/prior.hpp"
#include "castaway/core/regions.hpp"
#include "castaway/geo/utc_time.hpp"
#include "castaway/report/geo_outputs.hpp"
#include "castaway/report/graticule.hpp"
#include "castaway/report/netcdf_map.hpp"
#include "castaway/report/routes.hpp"

namespace castaway {

using json = nlohmann::json;

namespace {

constexpr std::string_view kLogFormat = "castaway-console-log-1";

std::string base64(const unsigned char* data, std::size_t size) {
  static constexpr char digits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
    for (int s = 18; s >= 0; s -= 6) out += digits[(v >> s) & 63];
  }
  if (i < size) {
    const unsigned v = (data[i] << 16) | (i + 1 < size ? data[i + 1] << 8 : 0);
    out += digits[(v >> 18) & 63];
    out += digits[(v >> 12) & 63];
    out += i + 1 < size ? digits[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

json point(std::array<double, 2> p) { return json::array({p[0], p[1]}); }

json ring(const std::vector<std::array<double, 2>>& vertices) {
  json r = json::array();
  for (const auto& v : vertices) r.push_back(point(v));
  return r;
}

//! A polygon as rings of [x, y]: the outer first, then the holes.
json rings(const Polygon& polygon) {
  json r = json::array({ring(polygon.outer)});
  for (const auto& hole : polygon.holes) r.push_back(ring(hole));
  return r;
}

//! A grid as the console reads it: its south-west corner, cell size and cells a side.
json grid_view(const Grid& grid) {
  return {{"x_min", grid.x_min},
          {"y_min", grid.y_min},
          {"cell_size", grid.cell_size},
          {"nx", grid.nx},
          {"ny", grid.ny}};
}

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

ScenarioError refused(const std::string& field, const std::string& constraint) {
  return ScenarioError("request", 0, field, constraint);
}

//! The step boundary an input given for `time` applies at: the first k with k · dt >= time (to
//! 1e-9 of a step), never before `now`.
int boundary_at_or_after(std::optional<double> time, double dt, int now) {
  if (!time) return now;
  const double k = std::ceil(*time / dt - 1e-9);
  return std::max(now, static_cast<int>(std::max(0.0, k)));
}

}  // namespace

std::string to_string(SearcherStatus status) {
  switch (status) {
    case SearcherStatus::waiting:
      return "waiting";
    case SearcherStatus::searching:
      return "searching";
    case SearcherStatus::ended:
      return "ended";
    case SearcherStatus::home:
      return "home";
    case SearcherStatus::removed:
      return "removed";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// The log

InputLog::InputLog(const std::filesystem::path& path, const Scenario& scenario, bool append) : path_(path) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (append ? O_APPEND : O_EXCL);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0)
    throw std::runtime_error(path.string() + ": cannot " + (append ? "continue" : "start") +
                             " the input log: " + std::strerror(errno));
  const int fd = fd_;
  closer_ = std::shared_ptr<void>(nullptr, [fd](void*) { ::close(fd); });
  if (!append) {
    const json header = {
        {"format", kLogFormat}, {"scenario", scenario.name}, {"scenario_text", scenario.text}};
    write_line(header.dump(), true);
  }
}

void InputLog::write_line(const std::string& line, bool sync) {
  const std::string text = line + "\n";
  std::size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path_.string() + ": cannot write the input log: " + std::strerror(errno));
    }
    written += static_cast<std::size_t>(n);
  }
  if (sync && ::fdatasync(fd_) != 0)
    throw std::runtime_error(path_.string() + ": cannot sync the input log: " + std::strerror(errno));
}

void InputLog::input(const AcceptedInput& input) {
  const json record = {{"id", input.id}, {"apply_at_step", input.apply_at_step}, {"input", input.json}};
  write_line(record.dump(), true);
}

void InputLog::clock(int step) { write_line(json{{"clock", step}}.dump(), false); }

InputLog::Contents InputLog::read(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot read the input log");
  Contents contents;
  std::string line;
  int number = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  // A crash may cut the last line short (it was never acknowledged): it is left out.
  const bool cut = !lines.empty() && !json::accept(lines.back());
  for (std::size_t n = 0; n < lines.size() - (cut ? 1 : 0); ++n) {
    number = static_cast<int>(n) + 1;
    const auto where = [&] { return path.string() + ":" + std::to_string(number) + ": "; };
    json record;
    try {
      record = json::parse(lines[n]);
    } catch (const json::parse_error& e) {
      throw std::runtime_error(where() + "not a log record: " + e.what());
    }
    try {
      if (n == 0) {
        if (record.value("format", "") != kLogFormat)
          throw std::runtime_error("not a castaway console log (no header \"format\": \"" +
                                   std::string(kLogFormat) + "\")");
        contents.scenario_name = record.at("scenario").get<std::string>();
        contents.scenario_text = record.at("scenario_text").get<std::string>();
      } else if (record.contains("clock")) {
        contents.clock = std::max(contents.clock, record.at("clock").get<int>());
      } else {
        AcceptedInput input;
        input.id = record.at("id").get<long long>();
        input.apply_at_step = record.at("apply_at_step").get<int>();
        input.json = record.at("input").get<std::string>();
        if (!contents.inputs.empty() && input.id <= contents.inputs.back().id)
          throw std::runtime_error("input " + std::to_string(input.id) + " comes after input " +
                                   std::to_string(contents.inputs.back().id));
        contents.inputs.push_back(std::move(input));
      }
    } catch (const json::exception& e) {
      throw std::runtime_error(where() + "a record without its fields: " + e.what());
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(where() + e.what());
    }
  }
  if (number == 0) throw std::runtime_error(path.string() + ": the input log is empty");
  return contents;
}

// ---------------------------------------------------------------------------------------------
// The search

LiveSearch::LiveSearch(Scenario scenario, LiveOptions options, std::unique_ptr<InputLog> log)
    : scenario_(std::move(scenario)), options_(options), prepared_(prepare(scenario_)), log_(std::move(log)) {
  if (prepared_.problem.communication)
    throw std::invalid_argument(scenario_.name +
                                ": the console flies one shared belief; this team is decentralised "
                                "(team.planning: centralised)");
  if (scenario_.origin) frame_.emplace(*scenario_.origin);
  mission_ = std::make_unique<Mission>(prepared_.problem);
  prepared_.planner->reset();
  removed_.assign(prepared_.problem.searchers.size(), false);
  home_ = removed_;
  const int total = mission_->total_steps();
  keep_every_ = std::max(1, (total + options_.kept_beliefs - 1) / std::max(1, options_.kept_beliefs));
  keep_belief();
}

LiveSearch LiveSearch::replay(Scenario scenario, const InputLog::Contents& contents, LiveOptions options,
                              std::unique_ptr<InputLog> log) {
  if (contents.scenario_text != scenario.text)
    throw ScenarioError(
        scenario.source, 0, "",
        "the log is of another scenario (\"" + contents.scenario_name +
            "\", or the same name with other text): resume it with the scenario it was written for");
  LiveSearch search(std::move(scenario), options);
  // Taken again as they were: their ids and steps, without the checks they passed then.
  for (const AcceptedInput& logged : contents.inputs) {
    AcceptedInput input = logged;
    input.input = parse_operator_input(search.scenario_, input.json);
    search.next_id_ = input.id + 1;
    search.inputs_.push_back(std::move(input));
  }
  search.options_.keep_inline = true;  // the maps of the steps replayed are kept as they fly
  while (search.step() < contents.clock && !search.done()) (void)search.fly_step();
  search.options_.keep_inline = options.keep_inline;
  search.log_to(std::move(log));
  return search;
}

LiveSearch::~LiveSearch() = default;
LiveSearch::LiveSearch(LiveSearch&&) noexcept = default;
LiveSearch& LiveSearch::operator=(LiveSearch&&) noexcept = default;

std::size_t LiveSearch::pending() const { return inputs_.size() - next_due_; }

std::size_t LiveSearch::searcher_index(const std::string& name) const {
  const auto& team = mission_->problem().searchers;
  for (std::size_t s = 0; s < team.size(); ++s)
    if (team[s].name == name) return s;
  return team.size();
}

const geo::LocalFrame& LiveSearch::frame() const {
  if (!frame_)
    throw std::invalid_argument(scenario_.name + ": the scenario has no positions on the Earth (geography:)");
  return *frame_;
}

SearcherStatus LiveSearch::status(std::size_t s) const {
  if (removed_.at(s)) return SearcherStatus::removed;
  if (home_.at(s)) return SearcherStatus::home;
  const Searcher& searcher = mission_->problem().searchers.at(s);
  const double now = time();
  if (now < searcher.launch_time - 1e-9 * scenario_.dt) return SearcherStatus::waiting;
  if (mission_->done() || !searcher.flies(now, scenario_.dt)) return SearcherStatus::ended;
  return SearcherStatus::searching;
}

void LiveSearch::check(const OperatorInput& input) const {
  if (input.time && *input.time < time() - 1e-9 * scenario_.dt)
    throw refused("time", "lies before now (" + std::to_string(time()) +
                              " s): the search does not rewrite what it flew");
  const Grid& grid = mission_->filter().belief().grid();
  const auto on_grid = [&](std::array<double, 2> p) {
    return p[0] >= grid.x_min && p[0] <= grid.x_max() && p[1] >= grid.y_min && p[1] <= grid.y_max();
  };
  const auto grid_text = [&] {
    std::ostringstream s;
    s << "the grid now spans x " << grid.x_min << " to " << grid.x_max() << " m, y " << grid.y_min << " to "
      << grid.y_max() << " m";
    return s.str();
  };
  switch (input.kind) {
    case InputKind::sighting:
    case InputKind::datum:
    case InputKind::detection:
    case InputKind::false_alarm: {
      const std::string field =
          input.kind == InputKind::sighting || input.kind == InputKind::datum ? "prior" : "contact";
      if (!on_grid(prior_mean(input.distribution))) throw refused(field, "lies off the grid: " + grid_text());
      break;
    }
    case InputKind::area_searched: {
      const Belief area = [&] {
        try {
          return make_prior_belief(grid, input.distribution);
        } catch (const std::invalid_argument&) {
          throw refused("area", "lies off the grid: " + grid_text());
        }
      }();
      (void)area;
      break;
    }
    case InputKind::add_vehicle:
      if (searcher_index(input.vehicle.name) < mission_->problem().searchers.size())
        throw refused("vehicle.name", "is taken: \"" + input.vehicle.name + "\" is in the team already");
      if (!on_grid({input.vehicle.start.x, input.vehicle.start.y}))
        throw refused("vehicle.start", "lies off the grid: " + grid_text());
      break;
    case InputKind::remove_vehicle:
    case InputKind::send_home: {
      const std::size_t s = searcher_index(input.name);
      if (s >= mission_->problem().searchers.size())
        throw refused("name", "is not an aircraft of the team: \"" + input.name + "\"");
      if (removed_[s] || home_[s])
        throw refused("name", "\"" + input.name + "\" has left the search already");
      break;
    }
    case InputKind::replan:
      break;
  }
}

const AcceptedInput& LiveSearch::accept(std::string_view json_text) {
  AcceptedInput input;
  input.input = parse_operator_input(scenario_, json_text);
  check(input.input);
  if (mission_->done()) throw std::out_of_range("the mission is over: no input can apply");
  if (pending() >= options_.max_pending)
    throw std::length_error(std::to_string(pending()) + " inputs wait to be applied already (at most " +
                            std::to_string(options_.max_pending) + ")");
  input.id = next_id_;
  input.apply_at_step = boundary_at_or_after(input.input.time, scenario_.dt, step());
  input.json = std::string(json_text);
  if (log_) log_->input(input);  // on disk before it is taken
  ++next_id_;
  inputs_.push_back(std::move(input));
  return inputs_.back();
}

std::string LiveSearch::apply(const OperatorInput& input) {
  Mission& m = *mission_;
  const Grid grid = m.filter().belief().grid();
  const auto component = [&](const Prior& prior) {
    Belief c = make_prior_belief(grid, prior);
    if (const auto& land = m.problem().land) (void)remove_land(c, *land);
    return c;
  };
  const auto percent = [](double share) {
    std::ostringstream s;
    s.precision(3);
    s << 100.0 * share << " %";
    return s.str();
  };
  switch (input.kind) {
    case InputKind::sighting: {
      const Belief c = component(input.distribution);
      m.mix_in(c.cell_mass(), c.outside_mass(), input.weight);
      return "mixed in at weight " + percent(input.weight);
    }
    case InputKind::datum: {
      const Belief c = component(input.distribution);
      m.mix_in(c.cell_mass(), c.outside_mass(), 1.0);
      return "the belief is the new datum's prior";
    }
    case InputKind::area_searched: {
      // The share of each cell inside the area: a uniform prior over it puts area-share of the
      // area's mass in each cell.
      const Belief uniform = make_prior_belief(grid, input.distribution);
      const double area = std::holds_alternative<PolygonPrior>(input.distribution)
                              ? std::abs(polygon_area(std::get<PolygonPrior>(input.distribution).vertices))
                              : [&] {
                                  const auto& r = std::get<RectanglePrior>(input.distribution);
                                  return (r.max[0] - r.min[0]) * (r.max[1] - r.min[1]);
                                }();
      const double cell_area = grid.cell_size * grid.cell_size;
      std::vector<double> likelihood(grid.cell_count());
      for (std::size_t i = 0; i < likelihood.size(); ++i)
        likelihood[i] = 1.0 - input.pod * std::clamp(uniform.cell_mass()[i] * area / cell_area, 0.0, 1.0);
      return "removed " + percent(m.weigh(likelihood, 1.0)) + " of the belief";
    }
    case InputKind::detection:
    case InputKind::false_alarm: {
      const Belief c = make_prior_belief(grid, input.distribution);
      const double peak = *std::max_element(c.cell_mass().begin(), c.cell_mass().end());
      std::vector<double> likelihood(grid.cell_count());
      const bool found = input.kind == InputKind::detection;
      for (std::size_t i = 0; i < likelihood.size(); ++i) {
        const double density = c.cell_mass()[i] / peak;
        likelihood[i] = found ? density : 1.0 - input.pod * density;
      }
      const double removed = m.weigh(likelihood, found ? 0.0 : 1.0);
      return (found ? "the belief is concentrated at the contact (" : "removed ") + percent(removed) +
             (found ? " of it lay elsewhere)" : " of the belief");
    }
    case InputKind::add_vehicle: {
      const VehicleSpec& v = input.vehicle;
      const SensorSpec& spec = sensor_of(scenario_, v);
      const std::unique_ptr<SensorModel> sensor = spec.model.make();
      Searcher searcher = make_searcher(
          v.vehicle, std::make_shared<const DetectionTable>(*sensor, spec.threshold), v.start, v.name);
      searcher.launch_time = v.launch_time;
      searcher.endurance = v.endurance;
      searcher.altitude = altitude_of(scenario_, v);
      m.add_searcher(std::move(searcher));
      removed_.push_back(false);
      home_.push_back(false);
      prepared_.planner->reset();
      return "joined the team";
    }
    case InputKind::remove_vehicle:
    case InputKind::send_home: {
      const std::size_t s = searcher_index(input.name);
      if (s >= m.problem().searchers.size())
        throw std::invalid_argument("no aircraft \"" + input.name + "\"");
      if (removed_[s] || home_[s])
        throw std::invalid_argument("\"" + input.name + "\" has left the search already");
      m.end_search(s);
      m.request_plan();
      (input.kind == InputKind::send_home ? home_ : removed_)[s] = true;
      return input.kind == InputKind::send_home ? "sent home" : "removed from the search";
    }
    case InputKind::replan:
      m.request_plan();
      return "the team is planned again";
  }
  return "";
}

std::vector<const AcceptedInput*> LiveSearch::apply_due_inputs() {
  std::vector<const AcceptedInput*> applied;
  while (next_due_ < inputs_.size() && inputs_[next_due_].apply_at_step <= step()) {
    AcceptedInput& input = inputs_[next_due_++];
    try {
      input.outcome = apply(input.input);
    } catch (const std::exception& e) {
      input.outcome = std::string("not applied: ") + e.what();
    }
    applied.push_back(&input);
  }
  return applied;
}

std::vector<const AcceptedInput*> LiveSearch::apply_due() { return apply_due_inputs(); }

std::vector<const AcceptedInput*> LiveSearch::fly_step() {
  if (done()) return {};
  // Inputs are kept in the order taken; one due later waits, and so do those behind it (they were
  // all given for this boundary or a later one).
  std::vector<const AcceptedInput*> applied = apply_due_inputs();
  Mission& m = *mission_;
  Planner& planner = *prepared_.planner;
  if (m.needs_plan(planner)) {
    plan_ = m.plan(planner);
    plan_step_ = m.step();
  }
  m.advance();
  m.predict();
  (void)m.observe();
  if (log_) log_->clock(m.step());
  if (options_.keep_inline && keep_due()) keep_belief();
  return applied;
}

std::vector<std::vector<std::array<double, 2>>> LiveSearch::planned_paths() const {
  const auto& team = mission_->problem().searchers;
  const auto poses = mission_->poses();
  std::vector<std::vector<std::array<double, 2>>> paths(team.size());
  const double dt = scenario_.dt;
  for (std::size_t s = 0; s < team.size(); ++s) {
    Pose p = poses[s];
    paths[s].push_back({p.x, p.y});
    if (home_[s]) {
      paths[s].push_back({team[s].start.x, team[s].start.y});
      continue;
    }
    if (removed_[s] || status(s) == SearcherStatus::ended || s >= plan_.controls.size()) continue;
    const auto& commands = plan_.controls[s];
    const std::size_t from = static_cast<std::size_t>(step() - plan_step_);
    for (std::size_t k = from; k < commands.size(); ++k) {
      p = advance(p, commands[k], team[s].vehicle.speed, dt);
      paths[s].push_back({p.x, p.y});
    }
  }
  return paths;
}

void LiveSearch::keep_belief() { kept_[step()] = std::make_shared<const json>(belief_view(belief_frame())); }

std::shared_ptr<const json> LiveSearch::kept_view(int at) const {
  if (at >= step()) return nullptr;
  auto it = kept_.upper_bound(at);
  if (it == kept_.begin()) return nullptr;
  return std::prev(it)->second;
}

// ---------------------------------------------------------------------------------------------
// Views

json LiveSearch::scenario_view() const {
  const SearchProblem& problem = prepared_.problem;
  const Grid& grid = problem.prior.grid();
  json view = {{"name", scenario_.name},
               {"description", scenario_.description},
               {"origin", frame_ ? json{{"latitude", frame_->origin().latitude},
                                        {"longitude", frame_->origin().longitude}}
                                 : json(nullptr)},
               {"start_time",
                scenario_.start_time ? json(geo::format_utc_time(*scenario_.start_time)) : json(nullptr)},
               {"dt", scenario_.dt},
               {"duration", scenario_.duration},
               {"total_steps", mission_->total_steps()},
               {"grid", grid_view(grid)},
               {"planner", prepared_.planner->name()},
               {"belief_every", keep_every_}};
  json land = json::array();
  if (problem.land)
    for (const Polygon& p : problem.land->polygons()) land.push_back(rings(p));
  view["land"] = land;
  json zones = json::array();
  for (const NoFlyZone& z : problem.no_fly) {
    json r = json::array();
    for (const Polygon& p : z.area.polygons()) r.push_back(rings(p));
    zones.push_back({{"name", z.name},
                     {"polygons", r},
                     {"floor", finite_or_null(z.floor)},
                     {"ceiling", finite_or_null(z.ceiling)}});
  }
  view["no_fly"] = zones;
  json graticule = {{"parallels", json::array()}, {"meridians", json::array()}};
  if (frame_) {
    const Graticule g = graticule_lines(grid, *frame_);
    for (const auto& [name, lines] :
         {std::pair{"parallels", &g.parallels}, std::pair{"meridians", &g.meridians}})
      for (const GraticuleLine& line : *lines)
        graticule[name].push_back({{"label", line.label}, {"points", ring(line.points)}});
  }
  view["graticule"] = graticule;
  const auto mean = prior_mean(scenario_.prior);
  view["datums"] = json::array({{{"label", "datum"}, {"x", mean[0]}, {"y", mean[1]}}});
  return view;
}

json LiveSearch::state_view() const {
  const Mission& m = *mission_;
  const auto& team = m.problem().searchers;
  const MissionResult& result = m.result();
  const auto planned = planned_paths();
  json searchers = json::array();
  for (std::size_t s = 0; s < team.size(); ++s) {
    const Pose& p = m.poses()[s];
    const Track& track = result.tracks[s];
    searchers.push_back({{"name", team[s].name},
                         {"x", p.x},
                         {"y", p.y},
                         {"heading", p.heading},
                         {"status", to_string(status(s))},
                         {"detected", track.detected_total()},
                         {"planned", ring(planned[s])}});
  }
  json view = {{"step", step()},
               {"time", time()},
               {"total_steps", m.total_steps()},
               {"cumulative_pod", result.steps.empty() ? 0.0 : result.steps.back().cumulative_pod},
               {"done", done()},
               {"inputs", next_due_},
               {"pending", pending()},
               {"searchers", searchers}};
  view["utc"] = scenario_.start_time
                    ? json(geo::format_utc_time(geo::UtcTime{scenario_.start_time->seconds + time()}))
                    : json(nullptr);
  return view;
}

json LiveSearch::belief_view(std::optional<int> at, bool exact) const {
  if (at)
    if (const auto kept = kept_view(*at)) return *kept;
  return belief_view(belief_frame(), exact);
}

json LiveSearch::belief_view(const BeliefFrame& frame, bool exact) {
  const Belief& b = frame.belief;
  const Grid& grid = b.grid();
  const std::vector<double>& cells = b.cell_mass();
  const double peak = cells.empty() ? 0.0 : *std::max_element(cells.begin(), cells.end());
  std::string encoded;
  if (exact) {
    encoded = base64(reinterpret_cast<const unsigned char*>(cells.data()), cells.size() * sizeof(double));
  } else {
    std::vector<unsigned char> bytes(cells.size() * 2);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const auto v = static_cast<unsigned>(peak > 0.0 ? std::lround(65535.0 * cells[i] / peak) : 0);
      bytes[2 * i] = static_cast<unsigned char>(v & 0xff);
      bytes[2 * i + 1] = static_cast<unsigned char>(v >> 8);
    }
    encoded = base64(bytes.data(), bytes.size());
  }
  json regions = json::object();
  const std::array<double, 3> levels{0.5, 0.9, 0.95};
  const std::vector<ProbabilityRegion> found = probability_regions(b, levels);
  for (std::size_t l = 0; l < levels.size(); ++l) {
    json polygons = json::array();
    for (const Polygon& p : found[l].polygons) polygons.push_back(rings(p));
    regions[std::to_string(static_cast<int>(std::lround(100 * levels[l])))] = polygons;
  }
  return {{"step", frame.step},
          {"time", frame.time},
          {"grid", grid_view(grid)},
          {"max", peak},
          {"encoding", exact ? "f64" : "u16"},
          {"cells", encoded},
          {"outside", b.outside_mass()},
          {"regions", regions}};
}

json LiveSearch::input_record(const AcceptedInput& input) {
  json record = {
      {"id", input.id},
      {"kind", to_string(input.input.kind)},
      {"apply_at_step", input.apply_at_step},
      {"status",
       input.outcome ? (input.outcome->starts_with("not applied") ? "refused" : "applied") : "waiting"},
      {"outcome", input.outcome ? json(*input.outcome) : json(nullptr)}};
  try {
    record["input"] = json::parse(input.json);
  } catch (const json::exception&) {
    record["input"] = input.json;
  }
  // Where it is, for the map: the mean of its distribution.
  switch (input.input.kind) {
    case InputKind::sighting:
    case InputKind::datum:
    case InputKind::area_searched:
    case InputKind::detection:
    case InputKind::false_alarm: {
      const auto p = prior_mean(input.input.distribution);
      record["x"] = p[0];
      record["y"] = p[1];
      if (const auto* polygon = std::get_if<PolygonPrior>(&input.input.distribution))
        record["outline"] = ring(polygon->vertices);
      if (const auto* r = std::get_if<RectanglePrior>(&input.input.distribution))
        record["outline"] = ring({r->min, {r->max[0], r->min[1]}, r->max, {r->min[0], r->max[1]}});
      break;
    }
    default:
      break;
  }
  return record;
}

json LiveSearch::history_view() const {
  const MissionResult& result = mission_->result();
  json steps = json::array();
  for (const StepRecord& r : result.steps)
    steps.push_back({{"step", r.step}, {"time", r.time}, {"cumulative_pod", r.cumulative_pod}});
  json tracks = json::array(), shares = json::array();
  for (const Track& t : result.tracks) {
    json points = json::array();
    for (const Pose& p : t.poses) points.push_back(json::array({p.x, p.y}));
    tracks.push_back({{"name", t.searcher}, {"points", points}});
    shares.push_back({{"name", t.searcher}, {"detected", t.detected}});
  }
  json inputs = json::array();
  for (const AcceptedInput& input : inputs_) inputs.push_back(input_record(input));
  json beliefs = json::array();
  for (const auto& [k, view] : kept_) beliefs.push_back(k);
  return {{"steps", steps}, {"tracks", tracks}, {"shares", shares}, {"inputs", inputs}, {"beliefs", beliefs}};
}

// ---------------------------------------------------------------------------------------------
// Downloads

namespace {

//! A searcher's route: its track flown so far and the rest of its current plan, thinned.
Route live_route(const LiveSearch& search, std::size_t s, const std::vector<std::array<double, 2>>& planned) {
  const Mission& m = search.mission();
  const Searcher& searcher = m.problem().searchers[s];
  Track track = m.result().tracks[s];
  const double dt = search.scenario().dt;
  Pose last = track.poses.back();
  for (std::size_t k = 1; k < planned.size(); ++k) {
    const double heading = std::atan2(planned[k][1] - last.y, planned[k][0] - last.x);
    last = Pose{planned[k][0], planned[k][1], heading};
    track.poses.push_back(last);
    track.turn_rates.push_back(0.0);
    track.scanned.push_back(true);
    track.detected.push_back(0.0);
  }
  RouteOptions options;
  options.tolerance = search.scenario().outputs.route_tolerance;
  return thin_track(track, dt, options, m.problem().no_fly, searcher.altitude);
}

}  // namespace

std::string LiveSearch::route_plan(const std::string& name) const {
  const std::size_t s = searcher_index(name);
  if (s >= mission_->problem().searchers.size()) throw std::invalid_argument("no aircraft \"" + name + "\"");
  const Route route = live_route(*this, s, planned_paths()[s]);
  return qgc_plan(route, mission_->problem().searchers[s], frame(), mission_->problem().no_fly);
}

std::string LiveSearch::route_waypoints(const std::string& name) const {
  const std::size_t s = searcher_index(name);
  if (s >= mission_->problem().searchers.size()) throw std::invalid_argument("no aircraft \"" + name + "\"");
  const Route route = live_route(*this, s, planned_paths()[s]);
  return waypoint_list(route, mission_->problem().searchers[s], frame());
}

std::string LiveSearch::search_geojson() const {
  (void)frame();
  return castaway::search_geojson(scenario_, mission_->result(), {});
}

std::string LiveSearch::search_kml() const {
  (void)frame();
  return castaway::search_kml(scenario_, mission_->result(), {}, {});
}

std::string LiveSearch::belief_netcdf() const {
  const BeliefSnapshot now{time(), step(), belief()};
  NetcdfMapInfo info;
  info.scenario = scenario_.name;
  info.description = scenario_.description;
  return probability_map_netcdf(std::span(&now, 1), frame(), scenario_.start_time, info);
}

}  // namespace castaway
