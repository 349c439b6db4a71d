#include "output/run_output.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "config/text_file.hpp"
#include "core/constants.hpp"
#include "core/error.hpp"
#include "output/fields.hpp"
#include "output/number_text.hpp"

namespace rocket6::output {
namespace fs = std::filesystem;

OutputDirectory::OutputDirectory(std::string final_dir, const std::vector<std::string>& inputs,
                                 bool overwrite, InterruptCleanup* interrupt)
    : final_dir_(std::move(final_dir)), inputs_(inputs), interrupt_(interrupt) {
  fs::path final_path(final_dir_);
  if (final_path.filename().empty()) final_path = final_path.parent_path();
  const std::string user_dir = final_dir_;
  final_dir_ = final_path.string();
  place_ = CheckResultDirectory(final_dir_, ResultKind::kRun, inputs_, overwrite);
  staging_dir_ = fmt::format("{}.partial-{}", final_dir_, ::getpid());
  std::error_code ec;
  fs::remove_all(staging_dir_, ec);
  if (interrupt_ != nullptr) interrupt_->Add(staging_dir_);
  fs::create_directories(staging_dir_, ec);
  if (ec) {
    if (interrupt_ != nullptr) interrupt_->Drop(staging_dir_);
    throw core::InputError({user_dir, 0, 0, ""},
                           fmt::format("cannot create the output directory: {}", ec.message()));
  }
  config::WriteTextFile(File(kMarkerFile), MarkerText(ResultKind::kRun));
}

OutputDirectory::~OutputDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_dir_, ec);
    if (interrupt_ != nullptr) interrupt_->Drop(staging_dir_);
  }
}

std::string OutputDirectory::File(const std::string& name) const {
  return (fs::path(staging_dir_) / name).string();
}

void OutputDirectory::Commit() {
  // An interruption waits until the result is in place (or cleans up before it is moved).
  std::unique_lock<std::mutex> hold;
  if (interrupt_ != nullptr) hold = interrupt_->Hold();
  std::error_code ec;
  if (place_ == Place::kShared) {
    // The user's files stay: the run's own files are moved in one by one, each replacing only
    // the same file of an earlier run (never an input).
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(staging_dir_)) files.push_back(e.path());
    for (const auto& f : files) {
      const fs::path target = fs::path(final_dir_) / f.filename();
      for (const auto& input : inputs_) {
        if (SamePath(target.string(), input)) {
          throw core::InputError({target.string(), 0, 0, ""},
                                 "is an input of this run: refusing to replace it");
        }
      }
    }
    for (const auto& f : files) {
      fs::rename(f, fs::path(final_dir_) / f.filename(), ec);
      if (ec) {
        throw core::OutputError(fmt::format(
            "cannot write {}: {}", (fs::path(final_dir_) / f.filename()).string(), ec.message()));
      }
    }
    fs::remove(staging_dir_, ec);
  } else {
    const std::string old_dir = fmt::format("{}.old-{}", final_dir_, ::getpid());
    const bool had_old = fs::exists(final_dir_, ec);
    if (had_old) {
      fs::rename(final_dir_, old_dir, ec);
      if (ec)
        throw core::OutputError(fmt::format("cannot replace {}: {}", final_dir_, ec.message()));
    }
    fs::rename(staging_dir_, final_dir_, ec);
    if (ec) {
      throw core::OutputError(fmt::format("cannot create {}: {}", final_dir_, ec.message()));
    }
    // The old directory held a result of rocket6's and nothing else (CheckResultDirectory).
    if (had_old) fs::remove_all(old_dir, ec);
  }
  committed_ = true;
  if (interrupt_ != nullptr) {
    hold.unlock();
    interrupt_->Drop(staging_dir_);
  }
}

CsvTrajectoryWriter::CsvTrajectoryWriter(const std::string& file, std::vector<std::size_t> columns)
    : file_(file), columns_(std::move(columns)), queue_(kQueueSize) {
  if (columns_.empty()) {
    for (std::size_t k = 0; k < kTrajectoryColumns.size(); ++k) columns_.push_back(k);
  }
  f_ = std::fopen(file.c_str(), "w");
  if (f_ == nullptr) {
    throw core::OutputError(fmt::format("cannot write {}: {}", file, std::strerror(errno)));
  }
  std::vector<const char*> names;
  for (const std::size_t k : columns_) names.push_back(kTrajectoryColumns[k].name);
  fmt::print(f_, "{}\n", fmt::join(names, ","));
  writer_ = std::thread([this] { WriteRows(); });
}

CsvTrajectoryWriter::~CsvTrajectoryWriter() {
  Stop();
  if (f_ != nullptr) std::fclose(f_);
}

void CsvTrajectoryWriter::Record(const sim::Observation& o) {
  bool wake;
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return count_ < kQueueSize; });
    queue_[(head_ + count_) % kQueueSize] = o;
    ++count_;
    // The writer is woken for batches, not for every row: a wake-up per row costs more than
    // the row (thousands of context switches a run).
    wake = count_ == kBatch;
  }
  if (wake) changed_.notify_all();
}

void CsvTrajectoryWriter::WriteRows() {
  // 12 significant digits: better than a millimetre in position and 1e-9 deg in latitude.
  // WriteG12 writes what printf's %.12g does, in a third of std::to_chars's time.
  constexpr std::size_t kMaxField = 24;  // "-1.23456789012e-308," and room to spare
  std::array<char, std::tuple_size_v<decltype(kTrajectoryColumns)> * kMaxField + 1> row;
  while (true) {
    std::size_t first, n;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return count_ >= kBatch || closing_; });
      if (count_ == 0) return;  // closing, and everything written
      first = head_;
      n = count_;
    }
    // The n samples from `first` are this thread's until it hands them back below.
    for (std::size_t k = 0; k < n; ++k) {
      const sim::Observation& o = queue_[(first + k) % kQueueSize];
      char* out = row.data();
      for (const std::size_t c : columns_) {
        out = WriteG12(out, o.*(kTrajectoryColumns[c].value));
        *out++ = ',';
      }
      out[-1] = '\n';
      const auto size = static_cast<std::size_t>(out - row.data());
      if (std::fwrite(row.data(), 1, size, f_) != size && !write_failed_) {
        write_failed_ = true;
        write_errno_ = errno;
      }
    }
    {
      const std::lock_guard lock(mutex_);
      head_ = (head_ + n) % kQueueSize;
      count_ -= n;
    }
    changed_.notify_all();
  }
}

void CsvTrajectoryWriter::Stop() {
  if (!writer_.joinable()) return;
  {
    const std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  writer_.join();
}

void CsvTrajectoryWriter::Close() {
  Stop();
  if (f_ == nullptr) return;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (write_failed_ || !closed) {
    if (write_errno_ == 0) write_errno_ = errno;
    throw core::OutputError(
        fmt::format("error writing {}: {}", file_, std::strerror(write_errno_)));
  }
}

long PeakResidentKib() {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  long kib = -1;
  char line[256];
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
  }
  std::fclose(f);
  return kib;
}

namespace {

nlohmann::json PeakJson(const sim::EnvelopePeak& p) {
  return {{"value", p.value}, {"time_s", p.time_s}};
}

// A limit back in the unit it was given in, to 12 significant digits: the round trip through
// SI (30 deg/s to rad/s and back) would otherwise show as 29.999999999999996.
nlohmann::json OptionalJson(const std::optional<double>& v, double scale) {
  if (!v) return nullptr;
  return std::stod(fmt::format("{:.12g}", *v * scale));
}

// LTG's convergence and turn-rate saturation (docs/outputs.md, "guidance"); run times, the
// guidance clock's times moved by its start. null where guidance never ran a cycle.
nlohmann::json GuidanceJson(const sim::Scenario& scenario,
                            const std::optional<sim::GuidanceReport>& report) {
  if (!report) return nullptr;
  const gnc::LtgConvergence& c = report->ltg;
  const auto& p = scenario.guidance.ltg;
  const auto run_time = [&](double t_guidance_s) {
    return t_guidance_s < 0.0 ? nlohmann::json(nullptr)
                              : nlohmann::json(report->start_time_s + t_guidance_s);
  };
  nlohmann::json j;
  j["converged_at_cutoff"] = report->converged_at_cutoff
                                 ? nlohmann::json(*report->converged_at_cutoff)
                                 : nlohmann::json(nullptr);
  j["converged_time_s"] = run_time(c.first_converged_s);
  j["last_converged_time_s"] = run_time(c.last_converged_s);
  j["final_tgo_change_s"] = c.tgo_change_s;
  j["convergence_tolerance_s"] = p.convergence_tgo_tol_s;
  j["convergence_cycles"] = p.convergence_cycles;
  j["saturated_s"] = c.saturated_s;
  j["saturated_cycles"] = c.saturated_cycles;
  j["turn_rate_limit_radps"] = p.turn_rate_limit_radps;
  j["max_turn_rate_radps"] = c.max_unlimited_turn_rate_radps;
  j["max_turn_rate_time_s"] = c.max_unlimited_turn_rate_radps > 0.0
                                  ? run_time(c.max_unlimited_turn_rate_time_s)
                                  : nlohmann::json(nullptr);
  return j;
}

// An orbital mission's design and its transfer (guidance.kick; docs/orbit.md): the transfer
// orbit the ascent was aimed at and what it reached, and the kick's designed burn.
nlohmann::json KickJson(const sim::GuidanceParams::Kick& kick, const sim::Scenario& scenario,
                        const sim::VehicleSim& sim) {
  const auto& t = scenario.guidance.ltg.target;
  const double a = scenario.plant.earth.semi_major_axis_m;
  nlohmann::json j = {{"circular_radius_m", kick.ltg.target.radius_m},
                      {"circular_altitude_m", kick.ltg.target.radius_m - a},
                      {"circular_speed_mps", kick.ltg.target.speed_mps},
                      {"design_gain_mps", kick.delta_v_design_mps},
                      {"design_reserve_mps", kick.reserve_mps},
                      {"design_burn_s", kick.burn_time_s},
                      {"transfer_target",
                       {{"radius_m", t.radius_m},
                        {"inertial_speed_mps", t.speed_mps},
                        {"flight_path_angle_deg", t.flight_path_angle_rad * core::kRadToDeg},
                        {"perigee_radius_m", kick.transfer_perigee_radius_m}}}};
  if (const auto& tr = sim.transfer()) {
    j["transfer"] = {{"time_s", tr->time_s},
                     {"radius_error_m", tr->radius_error_m},
                     {"speed_error_mps", tr->speed_error_mps},
                     {"flight_path_angle_error_deg", tr->flight_path_angle_error_deg},
                     {"perigee_altitude_m", tr->perigee_altitude_m},
                     {"apogee_altitude_m", tr->apogee_altitude_m},
                     {"fuel_remaining_kg", tr->fuel_remaining_kg}};
  } else {
    j["transfer"] = nullptr;  // the ascent never cut off, or the kick's guidance never started
  }
  return j;
}

}  // namespace

nlohmann::json EnvelopeJson(const sim::EnvelopeLimits& l, const sim::EnvelopeReport& e) {
  nlohmann::json j;
  j["max"] = {{"alpha_total_deg", PeakJson(e.alpha_total_deg)},
              {"alpha_total_high_qbar_deg", PeakJson(e.alpha_total_high_qbar_deg)},
              {"beta_deg", PeakJson(e.beta_deg)},
              {"qbar_alpha_kpa_deg", PeakJson(e.qbar_alpha_kpadeg)},
              {"normal_load_g", PeakJson(e.normal_load_g)},
              {"lateral_load_g", PeakJson(e.lateral_load_g)},
              {"axial_load_g", PeakJson(e.axial_load_g)},
              {"body_rate_degps", PeakJson(e.body_rate_degps)},
              {"qbar_pa", PeakJson(e.qbar_pa)}};
  j["alpha_outside_tables_s"] = e.alpha_outside_tables_s;
  j["table_lookups_outside_data"] = {{"alpha_steps", e.alpha_outside_table_steps},
                                     {"alpha_s", e.alpha_outside_table_any_qbar_s},
                                     {"mach_steps", e.mach_outside_table_steps},
                                     {"mach_s", e.mach_outside_table_s}};
  j["limits"] = {
      {"alpha_limit_deg", OptionalJson(l.alpha_total_max_rad, core::kRadToDeg)},
      {"alpha_limit_min_qbar_pa", l.alpha_qbar_threshold_pa},
      {"qbar_alpha_limit_kpa_deg", OptionalJson(l.qbar_alpha_max_parad, 1e-3 * core::kRadToDeg)},
      {"load_limit_g", OptionalJson(l.load_factor_max_g, 1.0)},
      {"axial_load_limit_g", OptionalJson(l.axial_load_max_g, 1.0)},
      {"body_rate_limit_degps", OptionalJson(l.body_rate_max_radps, core::kRadToDeg)},
      {"table_range_min_qbar_pa", l.table_qbar_threshold_pa}};
  j["exceeded"] = nlohmann::json::array();
  for (const auto& x : e.exceeded) {
    j["exceeded"].push_back({{"limit", sim::EnvelopeLimitName(x.limit)},
                             {"first_time_s", x.first_time_s},
                             {"worst", x.worst},
                             {"limit_value", x.limit_value}});
  }
  return j;
}

nlohmann::json MakeSummary(const sim::Scenario& scenario, const sim::VehicleSim& sim,
                           const RunRecord& record, double wall_time_s) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  // The run's outcome (RunRecord: failed, target_not_reached, envelope_exceeded, completed).
  j["status"] = OutcomeName(record.outcome);
  if (sim.status() == sim::RunStatus::kFailed) {
    j["failure_reason"] = sim.failure_reason();
  } else if (!record.reason.empty()) {
    j["reason"] = record.reason;
  }
  j["wall_time_s"] = wall_time_s;
  j["peak_rss_kib"] = PeakResidentKib();
  j["steps"] = sim.steps();
  j["step_s"] = scenario.run.step.Seconds();
  // The launch heading flown: the written psi_deg, initial.launch_azimuth_deg, or the azimuth
  // the mission step designed for a target plane over the rotating Earth.
  if (scenario.guidance.configured) {
    j["launch_azimuth_deg"] = scenario.initial.euler_BD.psi_rad * core::kRadToDeg;
  }
  // Which navigation models the run has: the outputs of an absent one are left out.
  const bool has_ins = !scenario.navigation.ins.ideal;
  const bool has_gps = sim.gps().has_value();
  const bool has_star = sim.star_tracker().has_value();
  const auto shown = [&](const Column& c) {
    const std::string_view g = c.group;
    return !((g == "ins" && !has_ins) || (g == "gps" && !has_gps) || (g == "star" && !has_star));
  };
  j["events"] = nlohmann::json::array();
  for (const auto& e : sim.events()) {
    nlohmann::json ev = {{"name", e.name}, {"time_s", e.time_s}};
    if (!e.sequence.empty()) ev["sequence"] = e.sequence;
    if (e.fuel_left_kg) ev["fuel_left_kg"] = *e.fuel_left_kg;
    // A snapshot of the state at the event: where, how fast, which way, in what air, how heavy.
    nlohmann::json state = nlohmann::json::object();
    for (const auto& c : kTrajectoryColumns) {
      const std::string_view g = c.group;
      if (g == "position" || g == "velocity" || g == "attitude" || g == "aero" ||
          g == "propulsion") {
        state[c.name] = e.state.*(c.value);
      }
    }
    ev["state"] = state;
    j["events"].push_back(ev);
  }
  j["warnings"] = sim.warnings();
  if (record.insertion) {
    nlohmann::json in = nlohmann::json::object();
    for (const ResultField& f : kResultFields) {
      if (f.summary_key == nullptr) continue;
      const std::string_view key = f.summary_key;
      const std::size_t dot = key.find('.');
      if (key.starts_with("navigation.") && !(key.find("gps_") != key.npos ? has_gps : has_ins)) {
        continue;
      }
      const std::optional<double> v = f.value(record);
      if (!v) continue;
      if (dot == key.npos) {
        in[std::string(key)] = *v;
      } else {
        in[std::string(key.substr(0, dot))][std::string(key.substr(dot + 1))] = *v;
      }
    }
    if (!in.contains("navigation")) in["navigation"] = nlohmann::json::object();
    in["suborbital"] = record.insertion->suborbital;
    if (const auto& plane = scenario.guidance.ltg.plane) {
      // The plane reached against the target's (only with guidance.target.inclination_deg).
      const sim::Insertion& ins = *record.insertion;
      in["plane"] = {{"target_inclination_deg", plane->inclination_rad * core::kRadToDeg},
                     {"inclination_error_deg", ins.inclination_error_deg},
                     {"node_longitude_deg", ins.node_longitude_deg}};
      if (plane->sidereal_angle_at_liftoff_rad) {
        in["plane"]["node_right_ascension_deg"] = ins.node_right_ascension_deg;
      }
      if (plane->node_right_ascension_rad) {
        const double target_deg = *plane->node_right_ascension_rad * core::kRadToDeg;
        in["plane"]["target_node_right_ascension_deg"] = target_deg;
        in["plane"]["node_error_deg"] =
            std::remainder(target_deg - ins.node_right_ascension_deg, 360.0);
      }
    }
    j["insertion"] = in;
  }
  if (const auto& kick = scenario.guidance.kick) j["kick"] = KickJson(*kick, scenario, sim);
  if (!record.insertion && scenario.guidance.configured) {
    j["insertion"] = nullptr;  // guidance never cut the engine off
    if (const auto& sf = record.shortfall) {
      // What was still missing at the last stage's burn-out: desired minus achieved.
      j["shortfall"] = {{"time_s", sf->time_s},
                        {"radius_m", sf->radius_error_m},
                        {"inertial_speed_mps", sf->speed_error_mps},
                        {"flight_path_angle_deg", sf->flight_path_angle_error_deg},
                        {"achieved_radius_m", sf->radius_m},
                        {"achieved_inertial_speed_mps", sf->inertial_speed_mps},
                        {"achieved_flight_path_angle_deg", sf->flight_path_angle_deg}};
    } else {
      j["shortfall"] = nullptr;
    }
  }
  if (record.envelope) j["envelope"] = EnvelopeJson(scenario.envelope, *record.envelope);
  // Navigation over the run: the sensors' work and the INS error at the end.
  nlohmann::json nav = {{"ins", has_ins ? "errors" : "ideal"}};
  if (has_gps) nav["gps_updates"] = sim.gps()->updates();
  if (has_gps && scenario.navigation.gps.budget.enabled) {
    // The error budget's receiver: lock lost to jerk, due updates missed, satellites replaced.
    nav["gps_lock_losses"] = sim.gps()->lock_losses();
    nav["gps_updates_without_lock"] = sim.gps()->updates_without_lock();
    nav["gps_satellite_changes"] = sim.gps()->satellite_changes();
  }
  if (has_gps && sim.nav_consistency().samples > 0) {
    // The filter's claimed sigmas against the INS's true error after each update.
    const auto& c = sim.nav_consistency();
    const auto n = static_cast<double>(c.samples);
    const auto fractions = [&](const std::array<int64_t, 3>& within) {
      return nlohmann::json::array({within[0] / (3 * n), within[1] / (3 * n), within[2] / (3 * n)});
    };
    nav["gps_consistency"] = {{"samples", c.samples},
                              {"mean_nees_position", c.nees_position_sum / n},
                              {"mean_nees_velocity", c.nees_velocity_sum / n},
                              {"mean_nis", c.nis_sum / n},
                              {"position_within_1_2_3_sigma", fractions(c.position_within)},
                              {"velocity_within_1_2_3_sigma", fractions(c.velocity_within)}};
    if (scenario.navigation.gps.accel_scale_state) {
      nav["accel_scale_estimate_x"] = sim.ins().accel_scale_correction_x();
      nav["accel_scale_error_x"] = sim.ins().instrument_errors().accel_scale.x();
    }
  }
  if (has_star) {
    nav["star_fixes"] = sim.star_tracker()->fixes();
    // Due fixes not made: too fast a turn, or the tracker unavailable (its limits).
    nav["star_fixes_rate_limited"] = sim.star_tracker()->fixes_rate_limited();
    nav["star_fixes_unavailable"] = sim.star_tracker()->fixes_unavailable();
  }
  if (has_ins) {
    nav["final_position_error_m"] = sim.ins().position_error_I().norm();
    nav["final_velocity_error_mps"] = sim.ins().velocity_error_I().norm();
    nav["final_tilt_error_mrad"] = sim.ins().tilt_I().norm() * 1e3;
  }
  j["navigation"] = nav;
  // The RCS: output changes per axis, and per stage the firings, the time on and the angular
  // impulse of each axis, tallied inside the flight.
  const auto& sw = sim.rcs_switch_count();
  nlohmann::json rcs = {{"switch_count", {{"roll", sw[0]}, {"pitch", sw[1]}, {"yaw", sw[2]}}}};
  rcs["stages"] = nlohmann::json::array();
  constexpr const char* kAxes[] = {"roll", "pitch", "yaw"};
  const auto& tally = sim.rcs_tally();
  for (std::size_t k = 0; k < tally.size(); ++k) {
    nlohmann::json st = {{"stage", k + 1}};
    for (int a = 0; a < 3; ++a) {
      st[kAxes[a]] = {{"pulses", tally[k].pulses[a]},
                      {"on_time_s", tally[k].on_time_s[a]},
                      {"impulse_Nms", tally[k].impulse_Nms[a]}};
      if (scenario.control.rcs_thrusters.enabled) {
        st[kAxes[a]]["propellant_kg"] = tally[k].propellant_kg[a];
        st[kAxes[a]]["min_pulse_s"] = tally[k].min_pulse_s[a];
      }
    }
    if (scenario.control.rcs_thrusters.enabled) st["propellant_kg"] = tally[k].PropellantKg();
    rcs["stages"].push_back(st);
  }
  j["rcs"] = rcs;
  // How each stage was pointed while it burned: the nozzle's peaks and the pointing error.
  nlohmann::json pointing = nlohmann::json::array();
  const auto& pt = sim.pointing_tally();
  for (std::size_t k = 0; k < pt.size(); ++k) {
    const auto& p = pt[k];
    nlohmann::json st = {{"stage", k + 1},
                         {"nozzle_steering", scenario.control.nozzle_steering.enabled},
                         {"max_nozzle_deflection_deg", p.max_deflection_rad * core::kRadToDeg},
                         {"max_nozzle_rate_degps", p.max_deflection_rate_radps * core::kRadToDeg},
                         {"pointing_samples", p.samples}};
    if (p.samples > 0) {
      st["pointing_error_rms_deg"] =
          std::sqrt(p.pointing_error_sq_sum_rad2 / static_cast<double>(p.samples)) *
          core::kRadToDeg;
      st["max_pointing_error_deg"] = p.max_pointing_error_rad * core::kRadToDeg;
    }
    pointing.push_back(st);
  }
  j["pointing"] = pointing;
  if (scenario.guidance.configured) j["guidance"] = GuidanceJson(scenario, sim.guidance_report());
  // The gravity turn's pre-flight design (sim/ascent_design.hpp), when the mission step made it.
  if (const auto& d = scenario.ascent_design) {
    j["ascent_design"] = {
        {"kick_pitch_deg", d->kick_pitch_rad * core::kRadToDeg},
        {"converged", d->converged},
        {"note", d->note},
        {"flights", d->flights},
        {"fuel_left_kg", d->fuel_left_kg},
        {"zero_lift_time_s", d->zero_lift_time_s},
        {"staging_steer_angle_deg", d->staging_steer_angle_rad * core::kRadToDeg},
        {"staging_qbar_pa", d->staging_qbar_pa},
        {"stage1_qbar_alpha_max_kpa_deg", d->stage1_qbar_alpha_max_parad * core::kRadToDeg / 1e3},
        {"stage1_alpha_total_high_qbar_max_deg", d->stage1_alpha_max_rad * core::kRadToDeg}};
    if (const auto& o = d->optimised) {
      nlohmann::json coasts = nlohmann::json::array();
      for (const auto& c : o->coasts) {
        coasts.push_back({{"ignite_stage", c.ignite_stage},
                          {"event", scenario.sequence[c.events.back()].name},
                          {"written_s", c.written_s},
                          {"coast_s", c.coast_s}});
      }
      j["ascent_design"]["optimised"] = {
          {"kick_start_s", o->kick_start_s},
          {"kick_rate_degps", o->kick_rate_radps * core::kRadToDeg},
          {"coasts", coasts},
          {"flights", o->flights},
          {"default",
           {{"kick_pitch_deg", o->default_kick_pitch_rad * core::kRadToDeg},
            {"fuel_left_kg", o->default_fuel_left_kg},
            {"converged", o->default_converged},
            {"flights", o->default_flights}}},
          {"fuel_gain_kg", d->fuel_left_kg - o->default_fuel_left_kg}};
    }
  }
  const sim::Observation o = sim.Observe();
  nlohmann::json fin;
  for (const auto& c : kTrajectoryColumns) {
    if (shown(c)) fin[c.name] = o.*(c.value);
  }
  const auto& s = sim.state();
  fin["r_BI_I_m"] = {s.r_BI_I().x(), s.r_BI_I().y(), s.r_BI_I().z()};
  fin["v_BI_I_mps"] = {s.v_BI_I().x(), s.v_BI_I().y(), s.v_BI_I().z()};
  const auto q = s.q_IB();
  fin["q_IB"] = {q.w(), q.x(), q.y(), q.z()};
  j["final"] = fin;
  return j;
}

}  // namespace rocket6::output
