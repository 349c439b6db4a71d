// _rocket6: the Python binding (pybind11) of the runner, campaign and sweep layers. A front
// end like the command line: it converts arguments and results and calls runner::, mc:: and
// sweep::; loading, flying and writing stay there. The package python/rocket6 wraps it.
//
// Long calls release the GIL and fly on a thread of their own while the calling thread looks
// for signals every 50 ms: Ctrl-C (KeyboardInterrupt, or whatever Python's handler raises)
// sets the call's cancel flag, the flight or campaign stops at its next look (a campaign keeps
// its finished rows, so it resumes), and the exception is raised.
//
// A Simulation may be used from several Python threads: each call takes its mutex (with the
// GIL released while it waits, so that the thread holding it can take the GIL back), so the
// calls run one after the other instead of stepping one VehicleSim at once.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "dynamics/plant.hpp"
#include "mc/campaign.hpp"
#include "mc/commands.hpp"
#include "output/fields.hpp"
#include "output/plot.hpp"
#include "runner/runner.hpp"
#include "sweep/sweep.hpp"
#include "trade/payload_search.hpp"

namespace py = pybind11;
using namespace rocket6;

namespace {

/// A loaded scenario: what it was loaded from (a sweep loads it again with its points'
/// overrides) and its templates.
struct Scenario {
  runner::Source source;
  std::shared_ptr<const runner::Loaded> loaded;
};

/// Runs work(&cancel) on a thread of its own with the GIL released; Python's signal handlers
/// run every 50 ms on the calling thread, and one that raises cancels the work and is raised
/// once the work has stopped.
template <class F>
auto Interruptible(F work) -> decltype(work(static_cast<const std::atomic<bool>*>(nullptr))) {
  using R = decltype(work(static_cast<const std::atomic<bool>*>(nullptr)));
  std::atomic<bool> cancel{false};
  std::packaged_task<R()> task([&] { return work(&cancel); });
  std::future<R> done = task.get_future();
  std::optional<py::error_already_set> raised;
  {
    py::gil_scoped_release release;
    std::thread worker(std::move(task));
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (raised) continue;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        raised.emplace();  // takes the exception the handler raised
        cancel = true;
      }
    }
    worker.join();
  }
  if (raised) {
    try {
      done.get();
    } catch (const runner::Interrupted&) {
    }
    throw *raised;
  }
  return done.get();
}

std::size_t VehicleIndex(const Scenario& s, std::optional<std::size_t> vehicle) {
  const std::size_t n = s.loaded->vehicles.size();
  if (!vehicle && n > 1) {
    throw core::InputError({s.loaded->file, 0, 0, ""},
                           fmt::format("the deck has {} vehicles: pass vehicle=0 .. {}", n, n - 1));
  }
  const std::size_t k = vehicle.value_or(0);
  if (k >= n) {
    throw core::InputError({s.loaded->file, 0, 0, ""},
                           fmt::format("vehicle {} of a source with {} vehicles", k, n));
  }
  return k;
}

Scenario Load(const std::string& source, bool is_text, const std::string& directory,
              const std::vector<std::string>& overrides, std::optional<double> step_s,
              const std::optional<std::string>& integrator, bool lenient,
              const std::string& data_dir) {
  Scenario s;
  s.source.file = is_text ? "<string>" : source;
  if (is_text) {
    s.source.text = source;
    s.source.directory = directory;
  }
  s.source.overrides = runner::WithStep(overrides, step_s, integrator);
  s.source.lenient = lenient;
  s.source.data_dir = data_dir;
  py::gil_scoped_release release;
  s.loaded = std::make_shared<const runner::Loaded>(runner::Load(s.source));
  return s;
}

// The scenario loaded again with more overrides: --set's checks and messages, the source's
// file, text, step and data kept.
Scenario WithOverrides(const Scenario& s, const std::vector<std::string>& more) {
  Scenario t;
  t.source = s.source;
  t.source.overrides.insert(t.source.overrides.end(), more.begin(), more.end());
  py::gil_scoped_release release;
  t.loaded = std::make_shared<const runner::Loaded>(runner::Load(t.source));
  return t;
}

// A YAML value as Python's: mappings as dicts, sequences as lists, numbers as floats (an
// integer's text as int), true/false as bools, null as None, other scalars as str.
py::object FromYaml(const YAML::Node& n) {
  if (n.IsMap()) {
    py::dict d;
    for (const auto& kv : n) d[py::str(kv.first.as<std::string>())] = FromYaml(kv.second);
    return d;
  }
  if (n.IsSequence()) {
    py::list l;
    for (const auto& e : n) l.append(FromYaml(e));
    return l;
  }
  if (!n.IsDefined() || n.IsNull()) return py::none();
  const std::string text = n.Scalar();
  if (text == "true") return py::bool_(true);
  if (text == "false") return py::bool_(false);
  long long i = 0;
  if (YAML::convert<long long>::decode(n, i) && text.find_first_of(".eE") == std::string::npos) {
    return py::int_(i);
  }
  double x = 0.0;
  if (YAML::convert<double>::decode(n, x)) return py::float_(x);
  return py::str(text);
}

// The value of a dotted key (a.b[2].c) in the effective scenario, as used.
py::object Value(const Scenario& s, const std::string& key, std::size_t k) {
  YAML::Node node = YAML::Clone(s.loaded->vehicles.at(k).scenario.nominal().effective);
  const auto missing = [&](const std::string& why) {
    throw core::InputError({key, 0, 0, ""}, why + " (docs/scenarios.md lists the keys)");
  };
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    const std::string part =
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const std::size_t bracket = part.find('[');
    const std::string name = part.substr(0, bracket);
    if (name.empty() || !node.IsMap() || !node[name]) {
      missing(fmt::format("'{}' is not a key of the scenario as loaded", key.substr(0, dot)));
    }
    node = node[name];
    for (std::size_t b = bracket; b != std::string::npos; b = part.find('[', b + 1)) {
      const std::size_t close = part.find(']', b);
      std::size_t index = 0;
      const std::string digits =
          close == std::string::npos ? "" : part.substr(b + 1, close - b - 1);
      const bool whole =
          !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;
      if (whole) index = std::stoul(digits);
      if (!whole || !node.IsSequence() || index >= node.size()) {
        missing(fmt::format("'{}': no such list entry", key.substr(0, dot)));
      }
      node = node[index];
    }
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return FromYaml(node);
}

// The maximum-payload search: into `out` as rocket6 payload (quiet), or in memory. Returns
// payload.json's text and the table's.
py::dict MaxPayload(const Scenario& s, double reserve_kg, double precision_kg, double max_kg,
                    const std::string& out, bool resume) {
  trade::PayloadSearchSpec spec;
  spec.source = s.source;
  spec.reserve_kg = reserve_kg;
  spec.precision_kg = precision_kg;
  spec.max_kg = max_kg;
  trade::CheckPayloadSpec(spec);
  py::dict d;
  if (!out.empty()) {
    d["status"] = Interruptible([&](const std::atomic<bool>* cancel) {
      trade::PayloadRequest r{spec, out, resume, true, cancel};
      return trade::PayloadCommand(r);
    });
    return d;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const trade::PayloadSearchResult res = Interruptible([&](const std::atomic<bool>* cancel) {
    return trade::SearchMaximumPayload(spec,
                                       [&](double m) { return trade::FlyTrial(spec, m, cancel); });
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::string table = trade::PayloadTableHeader() + "\n";
  for (std::size_t k = 0; k < res.trials.size(); ++k) {
    table += trade::PayloadTableRow(k, res.trials[k]) + "\n";
  }
  d["json"] = trade::PayloadJson(spec, res, wall);
  d["table"] = table;
  return d;
}

py::array_t<double> Vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

py::array_t<double> Matrix(const Eigen::Matrix3d& m) {
  py::array_t<double> a({3, 3});
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a.mutable_at(i, j) = m(i, j);
  }
  return a;
}

py::dict ObservationDict(const sim::Observation& o) {
  py::dict d;
  for (const auto& c : output::kTrajectoryColumns) d[c.name] = o.*(c.value);
  return d;
}

// The trajectory as one array per column, by the trajectory.csv names, in their order.
py::dict Trajectory(const std::vector<sim::Observation>& samples) {
  py::dict d;
  const auto n = static_cast<py::ssize_t>(samples.size());
  for (const auto& c : output::kTrajectoryColumns) {
    py::array_t<double> a(n);
    double* p = a.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) p[i] = samples[static_cast<std::size_t>(i)].*(c.value);
    d[c.name] = a;
  }
  return d;
}

py::list Events(const sim::VehicleSim& sim) {
  py::list l;
  for (const auto& e : sim.events()) {
    py::dict d;
    d["name"] = e.name;
    d["time_s"] = e.time_s;
    if (!e.sequence.empty()) d["sequence"] = e.sequence;
    if (e.fuel_left_kg) d["fuel_left_kg"] = *e.fuel_left_kg;
    l.append(d);
  }
  return l;
}

py::dict Run(const Scenario& s, std::optional<int64_t> mc_run, std::optional<uint64_t> seed,
             const std::optional<std::string>& out, std::optional<std::size_t> vehicle) {
  const std::size_t k = VehicleIndex(s, vehicle);
  const runner::Loaded& loaded = *s.loaded;
  runner::MemoryRecorder memory;
  runner::RunDirectory dir;
  dir.translation = loaded.vehicles[k].translation;
  dir.mc_run = mc_run;
  dir.master_seed = seed;
  dir.also = &memory;
  const auto flight = Interruptible([&](const std::atomic<bool>* cancel) {
    scenario::LoadedScenario run = runner::SampleReplay(loaded, k, mc_run, seed);
    if (!out) return runner::Fly(std::move(run), &memory, cancel);
    dir.dir = runner::VehicleDirectory(loaded, k, *out);
    return runner::FlyToDirectory(std::move(run), dir, cancel);
  });
  py::dict r;
  r["status"] = output::OutcomeName(flight.record.outcome);
  r["reason"] = flight.sim->status() == sim::RunStatus::kFailed ? flight.sim->failure_reason()
                                                                : flight.record.reason;
  r["exit_status"] = output::ExitStatusOf(flight.record.outcome);
  r["summary_json"] = runner::RunSummary(flight, dir).dump();
  r["events"] = Events(*flight.sim);
  r["warnings"] = flight.sim->warnings();
  r["trajectory"] = Trajectory(memory.samples());
  r["wall_time_s"] = flight.wall_time_s;
  r["out"] = out ? py::cast(dir.dir) : py::none();
  return r;
}

// The command line's limit of --runs (CLI::Range of rocket6_main.cpp), with its message.
void CheckRuns(int64_t runs, int64_t min) {
  if (runs < min || runs > runner::kMaxCampaignRuns) {
    throw core::InputError({"--runs", 0, 0, ""}, fmt::format("Value {} not in range {} to {}", runs,
                                                             min, runner::kMaxCampaignRuns));
  }
}

py::dict Mc(const Scenario& s, int64_t runs, std::optional<uint64_t> seed, int threads,
            const std::string& out, bool resume, int64_t traces, bool progress) {
  VehicleIndex(s, std::nullopt);  // a deck of several vehicles: refused, naming vehicle=
  CheckRuns(runs, 1);
  mc::CampaignRequest request;
  request.scenario = s.source.file;
  request.overrides = s.source.overrides;
  request.runs = runs;
  request.seed = seed;
  request.out_dir = out;
  request.threads = threads;
  request.resume = resume;
  request.traces = traces;
  request.quiet = !progress;
  mc::CampaignOptions c = mc::CampaignOptionsOf(request, *s.loaded);
  const mc::CampaignResult r = Interruptible([&](const std::atomic<bool>* cancel) {
    c.cancel = cancel;
    return mc::RunCampaign(c);
  });
  py::dict d;
  d["statistics_json"] = r.statistics.dump();
  d["runs"] = r.runs;
  d["ran"] = r.ran;
  d["threads"] = r.threads;
  d["wall_time_s"] = r.wall_time_s;
  d["master_seed"] = c.spec.master_seed;
  return d;
}

py::dict Sweep(const Scenario& s, const std::vector<std::string>& vary, int64_t runs,
               std::optional<uint64_t> seed, int threads, const std::string& out, bool resume,
               bool progress, bool max_payload, double reserve_kg, double precision_kg) {
  if (runs != 0) CheckRuns(runs, 1);
  sweep::SweepOptions o;
  o.spec.source = s.source;
  for (const auto& v : vary) o.spec.axes.push_back(sweep::ParseAxis(v));
  o.spec.runs = runs;
  if (max_payload) {
    trade::PayloadSearchSpec p;
    p.reserve_kg = reserve_kg;
    p.precision_kg = precision_kg;
    trade::CheckPayloadSpec(p);
    if (runs != 0) {
      throw core::InputError({"max_payload", 0, 0, ""},
                             "a capability map flies a payload search per point: runs=0");
    }
    o.spec.payload = p;
  }
  o.spec.master_seed = seed;
  o.out_dir = out;
  o.threads = threads;
  o.resume = resume;
  o.show_progress = progress;
  const sweep::SweepResult r = Interruptible([&](const std::atomic<bool>* cancel) {
    o.cancel = cancel;
    return sweep::RunSweep(o);
  });
  py::dict d;
  d["points"] = r.points;
  d["ran"] = r.ran;
  d["threads"] = r.threads;
  d["wall_time_s"] = r.wall_time_s;
  d["table"] = r.table;
  return d;
}

/// One run stepped from Python: the run as sampled, its simulation, its samples.
class Simulation {
 public:
  Simulation(const Scenario& s, std::optional<int64_t> mc_run, std::optional<uint64_t> seed,
             std::optional<std::size_t> vehicle, bool record)
      : scenario_(s) {
    const std::size_t k = VehicleIndex(s, vehicle);
    run_ = std::make_unique<const scenario::LoadedScenario>(
        runner::SampleReplay(*s.loaded, k, mc_run, seed));
    sim_ = std::make_unique<sim::VehicleSim>(run_->scenario, record ? &memory_ : nullptr);
  }

  /// Steps n times (fewer when the run ends); returns whether it has ended.
  bool Step(int64_t n) {
    const auto lock = Lock();
    if (n <= 1000) {  // a few milliseconds at most: no thread of its own
      py::gil_scoped_release release;
      return runner::Advance(*sim_, runner::StepLimit::Steps(n));
    }
    return Interruptible([&](const std::atomic<bool>* cancel) {
      return runner::Advance(*sim_, runner::StepLimit::Steps(n), cancel);
    });
  }
  /// Steps until the simulation time reaches t_s or the run ends.
  bool RunUntil(double t_s) {
    const auto lock = Lock();
    const auto until = core::SimTime::FromSeconds(t_s);
    return Interruptible([&](const std::atomic<bool>* cancel) {
      return runner::Advance(*sim_, runner::StepLimit::Until(until), cancel);
    });
  }
  /// Steps to the run's end, then records its final state as Fly does.
  void Finish() {
    const auto lock = Lock();
    Interruptible(
        [&](const std::atomic<bool>* cancel) { return runner::Advance(*sim_, {}, cancel); });
    if (!finished_) sim_->RunToEnd();
    finished_ = true;
  }
  /// f(sim, samples) with the simulation held: what the read-only properties return.
  template <class F>
  auto Look(F f) {
    const auto lock = Lock();
    return f(*sim_, memory_.samples());
  }

 private:
  /// The simulation's mutex, waited for with the GIL released: the thread that holds it may
  /// need the GIL (Interruptible looks for signals), and a thread waiting with the GIL would
  /// deadlock with it. Returned with the GIL held again.
  std::unique_lock<std::mutex> Lock() {
    py::gil_scoped_release release;
    return std::unique_lock(mutex_);
  }

  Scenario scenario_;  // keeps the templates alive
  std::unique_ptr<const scenario::LoadedScenario> run_;
  runner::MemoryRecorder memory_;
  std::unique_ptr<sim::VehicleSim> sim_;
  bool finished_ = false;
  std::mutex mutex_;
};

const char* StatusName(sim::RunStatus s) {
  switch (s) {
    case sim::RunStatus::kRunning:
      return "running";
    case sim::RunStatus::kCompleted:
      return "completed";
    case sim::RunStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

py::dict PlantDict(const dynamics::PlantEval& e) {
  py::dict d;
  d["T_DI"] = Matrix(e.T_DI);
  d["T_BI"] = Matrix(e.T_BI);
  d["lat_rad"] = e.geodetic.lat_rad;
  d["lon_rad"] = e.geodetic.lon_rad;
  d["alt_m"] = e.geodetic.alt_m;
  d["v_BE_D_mps"] = Vector(e.v_BE_D);
  d["w_BE_B_radps"] = Vector(e.w_BE_B);
  d["v_WE_D_mps"] = Vector(e.v_WE_D);
  d["density_kgpm3"] = e.air.density_kgpm3;
  d["pressure_pa"] = e.air.pressure_pa;
  d["temperature_k"] = e.air.temperature_k;
  d["speed_of_sound_mps"] = e.air.speed_of_sound_mps;
  d["v_BA_B_mps"] = Vector(e.air_data.v_BA_B);
  d["airspeed_mps"] = e.air_data.airspeed_mps;
  d["alpha_rad"] = e.air_data.alpha_rad;
  d["beta_rad"] = e.air_data.beta_rad;
  d["alpha_total_rad"] = e.air_data.alpha_total_rad;
  d["phi_aero_rad"] = e.air_data.phi_aero_rad;
  d["mach"] = e.air_data.mach;
  d["qbar_pa"] = e.air_data.qbar_pa;
  d["mass_kg"] = e.mass.mass_kg;
  d["xcg_m"] = e.mass.xcg_m;
  d["roll_moi_kgm2"] = e.mass.roll_moi_kgm2;
  d["trans_moi_kgm2"] = e.mass.trans_moi_kgm2;
  d["f_aero_B_N"] = Vector(e.aero_loads.f_B_N);
  d["m_aero_B_Nm"] = Vector(e.aero_loads.m_B_Nm);
  d["f_B_N"] = Vector(e.loads.f_B_N);
  d["m_B_Nm"] = Vector(e.loads.m_B_Nm);
  d["f_sp_B_mps2"] = Vector(e.f_sp_B);
  d["g_I_mps2"] = Vector(e.g_I);
  return d;
}

}  // namespace

PYBIND11_MODULE(_rocket6, m) {
  m.attr("__version__") = ROCKET6_VERSION;
  // The tree it was built from: the package finds data/, scenarios/ and tools/ there unless it
  // ships its own copies (an installed package: setup.py).
  m.attr("source_dir") = ROCKET6_SOURCE_DIR;
  m.doc() = "rocket6's binding (pybind11); use the package rocket6, which wraps it.";
  // The exception type, made once when the module is imported (pybind11's way for a
  // translator, which cannot capture).
  static py::exception<core::InputError> scenario_error(m, "ScenarioError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const core::InputError& e) {
      // The command line's one line, without its "rocket6: error: ".
      scenario_error(runner::OneLine(e.what()).c_str());
    }
  });

  py::class_<Scenario>(m, "Scenario")
      .def_property_readonly("file", [](const Scenario& s) { return s.source.file; })
      .def_property_readonly("overrides", [](const Scenario& s) { return s.source.overrides; })
      .def_property_readonly("is_deck", [](const Scenario& s) { return s.loaded->is_deck; })
      .def_property_readonly("master_seed", [](const Scenario& s) { return s.loaded->master_seed; })
      .def_property_readonly("vehicles",
                             [](const Scenario& s) {
                               std::vector<std::string> names;
                               for (const auto& v : s.loaded->vehicles) names.push_back(v.name);
                               return names;
                             })
      .def(
          "effective_yaml",
          [](const Scenario& s, std::size_t k) {
            return scenario::EmitYaml(s.loaded->vehicles.at(k).scenario.nominal().effective);
          },
          py::arg("vehicle") = 0)
      .def(
          "dispersed",
          [](const Scenario& s, std::size_t k) {
            py::dict d;
            for (const auto& v : s.loaded->vehicles.at(k).scenario.nominal().dispersed) {
              d[py::str(v.key)] = v.value;
            }
            return d;
          },
          py::arg("vehicle") = 0)
      .def("value", &Value, py::arg("key"), py::arg("vehicle") = 0)
      .def("with_overrides", &WithOverrides, py::arg("overrides"));

  m.def("max_payload", &MaxPayload, py::arg("scenario"), py::arg("reserve_kg"),
        py::arg("precision_kg"), py::arg("max_kg"), py::arg("out"), py::arg("resume"));
  m.def("load", &Load, py::arg("source"), py::arg("is_text"), py::arg("directory"),
        py::arg("overrides"), py::arg("step"), py::arg("integrator"), py::arg("lenient"),
        py::arg("data_dir"));
  m.def("run", &Run, py::arg("scenario"), py::arg("mc_run"), py::arg("seed"), py::arg("out"),
        py::arg("vehicle"));
  m.def("mc", &Mc, py::arg("scenario"), py::arg("runs"), py::arg("seed"), py::arg("threads"),
        py::arg("out"), py::arg("resume"), py::arg("traces"), py::arg("progress"));
  m.def("sweep", &Sweep, py::arg("scenario"), py::arg("vary"), py::arg("runs"), py::arg("seed"),
        py::arg("threads"), py::arg("out"), py::arg("resume"), py::arg("progress"),
        py::arg("max_payload"), py::arg("reserve_kg"), py::arg("precision_kg"));
  m.def(
      "plot",
      [](const std::string& dir, const std::string& script) {
        py::gil_scoped_release release;
        return output::Plot(dir, script);
      },
      py::arg("dir"), py::arg("script"));
  m.def("trajectory_columns", [] {
    std::vector<std::string> names;
    for (const auto& c : output::kTrajectoryColumns) names.emplace_back(c.name);
    return names;
  });

  py::class_<Simulation>(m, "Simulation")
      .def(py::init<const Scenario&, std::optional<int64_t>, std::optional<uint64_t>,
                    std::optional<std::size_t>, bool>(),
           py::arg("scenario"), py::arg("mc_run"), py::arg("seed"), py::arg("vehicle"),
           py::arg("record"))
      .def("step", &Simulation::Step, py::arg("n"))
      .def("run_until", &Simulation::RunUntil, py::arg("time_s"))
      .def("finish", &Simulation::Finish)
      .def_property_readonly(
          "time_s",
          [](Simulation& s) {
            return s.Look([](const sim::VehicleSim& v, const auto&) { return v.time().Seconds(); });
          })
      .def_property_readonly(
          "steps",
          [](Simulation& s) {
            return s.Look([](const sim::VehicleSim& v, const auto&) { return v.steps(); });
          })
      .def_property_readonly(
          "done",
          [](Simulation& s) {
            return s.Look([](const sim::VehicleSim& v, const auto&) { return v.Done(); });
          })
      .def_property_readonly("status",
                             [](Simulation& s) {
                               return s.Look([](const sim::VehicleSim& v, const auto&) {
                                 return StatusName(v.status());
                               });
                             })
      .def_property_readonly(
          "failure_reason",
          [](Simulation& s) {
            return s.Look([](const sim::VehicleSim& v, const auto&) { return v.failure_reason(); });
          })
      .def_property_readonly("state",
                             [](Simulation& s) {
                               return s.Look([](const sim::VehicleSim& v, const auto&) {
                                 return Vector(v.state().x);
                               });
                             })
      .def_property_readonly(
          "events",
          [](Simulation& s) {
            return s.Look([](const sim::VehicleSim& v, const auto&) { return Events(v); });
          })
      .def("observe",
           [](Simulation& s) {
             return s.Look([](const sim::VehicleSim& v, const auto&) {
               return ObservationDict(v.Observe());
             });
           })
      .def("plant",
           [](Simulation& s) {
             return s.Look([](const sim::VehicleSim& v, const auto&) {
               return PlantDict(v.EvaluatePlant());
             });
           })
      .def("trajectory", [](Simulation& s) {
        return s.Look(
            [](const sim::VehicleSim&, const auto& samples) { return Trajectory(samples); });
      });
}
