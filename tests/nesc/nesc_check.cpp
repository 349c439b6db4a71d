// nesc_check: runs rocket6 on one NESC atmospheric check case (NASA/TM-2015-218675) and compares
// its trajectory with the envelope of the published reference simulations.
//
// Usage:
//   nesc_check --rocket6 PATH --scenario SCENARIO.yaml --refdir DIR/Atmos_NN_Name --out WORKDIR
//              --tolerances name=abs[:rel],... [--quantities a,b,c] [--report FILE.json]
//
// NASA defines no pass/fail tolerance for these cases, so a sample passes when our value lies
// inside [min, max] over the reference sims (each linearly interpolated to our output time),
// widened by tol = abs + rel * max(|min|, |max|). Angles are compared modulo 360 deg; psi and phi
// are not compared near gimbal lock (|theta| > 89.5 deg in our output or any reference sim).
//
// Exit status: 0 all samples inside the envelope, 1 a violation or a failed run, 2 bad usage,
// 77 reference data not found (ctest's SKIP_RETURN_CODE).

#include <fmt/core.h>
#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitUsage = 2;
constexpr int kExitSkip = 77;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Our output times may differ from the reference span's ends by float noise (sim 06 writes
// 30.00000000001368 for 30 s); times this close to the span count as inside and are clamped.
constexpr double kTimeSlack_s = 1e-6;

// psi and phi are ill-defined near theta = +-90 deg (3-2-1 gimbal lock).
constexpr double kGimbalLockPitch_deg = 89.5;

// Conversions from the reference files' US customary units (CASES.md).
constexpr double kFtToM = 0.3048;
constexpr double kSlugPerFt3ToKgPerM3 = 515.378818;
constexpr double kLbfPerFt2ToPa = 47.880258980;

/// One quantity that can be compared: our column, the reference column and the scale that
/// converts the reference value to our unit. The envelope widening is not here: it comes with
/// each check from scenarios/nesc/checks.json (tools/compare_nesc.py reads the same table).
struct QuantitySpec {
  const char* name;        ///< column in our trajectory.csv (SI or deg)
  const char* unit;        ///< unit of our column, for the table
  const char* ref_column;  ///< column in the NESC reference CSVs
  double ref_scale;        ///< ours = ref * ref_scale
  bool is_angle;           ///< compare modulo 360 deg
};

constexpr QuantitySpec kQuantities[] = {
    {"alt_m", "m", "altitudeMsl_ft", kFtToM, false},
    {"lat_deg", "deg", "latitude_deg", 1.0, false},
    {"lon_deg", "deg", "longitude_deg", 1.0, true},
    {"vn_mps", "m/s", "feVelocity_ft_s_X", kFtToM, false},
    {"ve_mps", "m/s", "feVelocity_ft_s_Y", kFtToM, false},
    {"vd_mps", "m/s", "feVelocity_ft_s_Z", kFtToM, false},
    {"psi_deg", "deg", "eulerAngle_deg_Yaw", 1.0, true},
    {"theta_deg", "deg", "eulerAngle_deg_Pitch", 1.0, true},
    {"phi_deg", "deg", "eulerAngle_deg_Roll", 1.0, true},
    {"p_degps", "deg/s", "bodyAngularRateWrtEi_deg_s_Roll", 1.0, false},
    {"q_degps", "deg/s", "bodyAngularRateWrtEi_deg_s_Pitch", 1.0, false},
    {"r_degps", "deg/s", "bodyAngularRateWrtEi_deg_s_Yaw", 1.0, false},
    {"rho_kgpm3", "kg/m^3", "airDensity_slug_ft3", kSlugPerFt3ToKgPerM3, false},
    {"mach", "-", "mach", 1.0, false},
    {"qbar_pa", "Pa", "dynamicPressure_lbf_ft2", kLbfPerFt2ToPa, false},
    // Inertial speed: the magnitude of the columns eiVelocity_ft_s_X, _Y, _Z.
    {"dvbi_mps", "m/s", "eiVelocity_ft_s", kFtToM, false},
};

constexpr const char* kDefaultQuantities =
    "alt_m,lat_deg,lon_deg,vn_mps,ve_mps,vd_mps,psi_deg,theta_deg,phi_deg,p_degps,q_degps,r_degps";

/// Bad command line: exit status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The check could not be carried out (run failed, unreadable file): exit status 1.
class CheckError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

const QuantitySpec* FindQuantity(std::string_view name) {
  for (const QuantitySpec& spec : kQuantities) {
    if (name == spec.name) return &spec;
  }
  return nullptr;
}

std::string KnownQuantityNames() {
  std::string names;
  for (const QuantitySpec& spec : kQuantities) {
    if (!names.empty()) names += ", ";
    names += spec.name;
  }
  return names;
}

std::string_view Trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> Split(std::string_view text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto end = text.find(separator, start);
    parts.emplace_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

/// Parses a whole string as a double; nullopt if it is not one number.
std::optional<double> ParseDouble(std::string_view text) {
  const std::string copy(Trim(text));
  if (copy.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(copy.c_str(), &end);
  if (end != copy.c_str() + copy.size()) return std::nullopt;
  if (errno == ERANGE && std::isfinite(value) && value != 0.0) return std::nullopt;
  return value;
}

/// Angle difference reduced to [-180, 180] deg.
double WrapDeg180(double angle_deg) { return std::remainder(angle_deg, 360.0); }

/// A numeric CSV file held by column. Empty fields read as NaN (missing).
struct CsvTable {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> columns;

  std::size_t Rows() const { return columns.empty() ? 0 : columns.front().size(); }

  const std::vector<double>* Column(std::string_view name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return &columns[i];
    }
    return nullptr;
  }
};

CsvTable ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw CheckError(fmt::format("cannot open {}", path.string()));
  CsvTable table;
  table.path = path.string();
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (Trim(line).empty()) continue;
    std::vector<std::string> fields = Split(line, ',');
    if (table.header.empty()) {
      for (std::string& field : fields) {
        std::string_view name = Trim(field);
        if (name.size() >= 2 && name.front() == '"' && name.back() == '"') {
          name = name.substr(1, name.size() - 2);
        }
        table.header.emplace_back(name);
      }
      table.columns.resize(table.header.size());
      continue;
    }
    if (fields.size() != table.header.size()) {
      throw CheckError(fmt::format("{}:{}: {} fields, header has {}", table.path, line_number,
                                   fields.size(), table.header.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (Trim(fields[i]).empty()) {
        table.columns[i].push_back(kNaN);
        continue;
      }
      const std::optional<double> value = ParseDouble(fields[i]);
      if (!value) {
        throw CheckError(fmt::format("{}:{}: column {}: '{}' is not a number", table.path,
                                     line_number, table.header[i], fields[i]));
      }
      table.columns[i].push_back(*value);
    }
  }
  if (table.header.empty()) throw CheckError(fmt::format("{}: empty file", table.path));
  return table;
}

/// Checks that a time column is present, finite and non-decreasing.
const std::vector<double>& TimeColumn(const CsvTable& table, std::string_view name) {
  const std::vector<double>* time = table.Column(name);
  if (time == nullptr) throw CheckError(fmt::format("{}: no column '{}'", table.path, name));
  if (time->empty()) throw CheckError(fmt::format("{}: no data rows", table.path));
  for (std::size_t i = 0; i < time->size(); ++i) {
    if (!std::isfinite((*time)[i]) || (i > 0 && (*time)[i] < (*time)[i - 1])) {
      throw CheckError(fmt::format("{}: column '{}' is not finite and non-decreasing at row {}",
                                   table.path, name, i + 1));
    }
  }
  return *time;
}

/// One reference simulation, converted to our units. values[q] is empty when the sim lacks
/// the column of kQuantities[q].
struct ReferenceSim {
  std::string name;  ///< e.g. "sim_01"
  std::vector<double> time_s;
  std::vector<std::vector<double>> values;
  /// Instants where the specific force jumps (a motor stops or starts): ThrustEvents.
  std::vector<double> thrust_events;

  bool Has(std::size_t quantity) const { return !values[quantity].empty(); }
  double Start() const { return time_s.front(); }
  double End() const { return time_s.back(); }

  /// Linear interpolation of a quantity to t (angles along the shorter arc). nullopt when t is
  /// outside this sim's span, the sim lacks the quantity, or a bracketing value is missing.
  std::optional<double> At(std::size_t quantity, double t, bool is_angle) const {
    if (!Has(quantity)) return std::nullopt;
    if (t < Start() - kTimeSlack_s || t > End() + kTimeSlack_s) return std::nullopt;
    const std::vector<double>& v = values[quantity];
    if (time_s.size() == 1) {
      return std::isfinite(v[0]) ? std::optional<double>(v[0]) : std::nullopt;
    }
    const double tc = std::clamp(t, Start(), End());
    auto upper = std::upper_bound(time_s.begin(), time_s.end(), tc);
    std::size_t i1 = static_cast<std::size_t>(upper - time_s.begin());
    i1 = std::clamp<std::size_t>(i1, 1, time_s.size() - 1);
    const std::size_t i0 = i1 - 1;
    const double v0 = v[i0];
    const double v1 = v[i1];
    const double dt = time_s[i1] - time_s[i0];
    const double frac = dt > 0.0 ? std::clamp((tc - time_s[i0]) / dt, 0.0, 1.0) : 1.0;
    if (frac == 0.0) return std::isfinite(v0) ? std::optional<double>(v0) : std::nullopt;
    if (frac == 1.0) return std::isfinite(v1) ? std::optional<double>(v1) : std::nullopt;
    if (!std::isfinite(v0) || !std::isfinite(v1)) return std::nullopt;
    const double step = is_angle ? WrapDeg180(v1 - v0) : v1 - v0;
    return v0 + frac * step;
  }
};

bool IsReferenceFileName(const std::string& name) {
  return name.size() > 10 && name.rfind("Atmos_", 0) == 0 &&
         name.find("_sim_") != std::string::npos && name.substr(name.size() - 4) == ".csv";
}

std::vector<fs::path> FindReferenceFiles(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code error;
  if (!fs::is_directory(dir, error)) return files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, error)) {
    if (entry.is_regular_file(error) && IsReferenceFileName(entry.path().filename().string())) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Below this change of the specific force between two sampling intervals (m/s^2) the
// acceleration is smooth; a motor stopping or starting changes it by 50-260 m/s^2 in case 17,
// drag and the falling mass by less than 1 m/s^2 per 0.1 s.
constexpr double kThrustJump_mps2 = 10.0;

/// The instants at which a reference sim's specific force (thrust and aerodynamics: the change
/// of the inertial velocity less gravitation, radial with the file's localGravity magnitude)
/// jumps. Between samples k and k+1 it is a_k = |(v_k+1 - v_k)/dt - g|. At the first jump
/// (between intervals J-1 and J) the event lies in interval J-1 or J; with a_before = a_J-2
/// and a_after = a_J+1 the time spent at the before level in those two intervals places it:
/// t = t_J-1 + dt ((a_J-1 - a_after) + (a_J - a_after)) / (a_before - a_after). Needs the
/// columns eiPosition_ft_X/Y/Z, eiVelocity_ft_s_X/Y/Z and localGravity_ft_s2; none without.
std::vector<double> ThrustEvents(const CsvTable& table, const std::string& path) {
  std::vector<double> events;
  const std::vector<double>* t = table.Column("time");
  const std::vector<double>* r[3] = {table.Column("eiPosition_ft_X"),
                                     table.Column("eiPosition_ft_Y"),
                                     table.Column("eiPosition_ft_Z")};
  const std::vector<double>* v[3] = {table.Column("eiVelocity_ft_s_X"),
                                     table.Column("eiVelocity_ft_s_Y"),
                                     table.Column("eiVelocity_ft_s_Z")};
  const std::vector<double>* g = table.Column("localGravity_ft_s2");
  if (t == nullptr || g == nullptr) return events;
  for (int i = 0; i < 3; ++i) {
    if (r[i] == nullptr || v[i] == nullptr) return events;
  }
  const std::size_t n = t->size();
  std::vector<double> a(n > 0 ? n - 1 : 0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double dt = (*t)[k + 1] - (*t)[k];
    if (!(dt > 0.0)) throw CheckError(fmt::format("{}: time does not advance at row {}", path, k));
    double rk = 0.0;
    for (int i = 0; i < 3; ++i) rk += std::pow(0.5 * ((*r[i])[k] + (*r[i])[k + 1]), 2);
    rk = std::sqrt(rk);
    const double gm = 0.5 * ((*g)[k] + (*g)[k + 1]);
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double r_mid = 0.5 * ((*r[i])[k] + (*r[i])[k + 1]);
      const double f = ((*v[i])[k + 1] - (*v[i])[k]) / dt + gm * r_mid / rk;
      sum += f * f;
    }
    a[k] = std::sqrt(sum) * kFtToM;
  }
  for (std::size_t j = 2; j + 1 < a.size(); ++j) {
    if (std::abs(a[j] - a[j - 1]) <= kThrustJump_mps2) continue;
    const double before = a[j - 2], after = a[j + 1];
    const double dt = (*t)[j] - (*t)[j - 1];
    const double f = ((a[j - 1] - after) + (a[j] - after)) / (before - after);
    events.push_back((*t)[j - 1] + dt * f);
    j += 2;  // past the two intervals of this event
  }
  return events;
}

ReferenceSim LoadReferenceSim(const fs::path& path) {
  const CsvTable table = ReadCsv(path);
  ReferenceSim sim;
  const std::string stem = path.stem().string();
  const auto at = stem.find("sim_");
  sim.name = at == std::string::npos ? stem : stem.substr(at);
  sim.time_s = TimeColumn(table, "time");
  sim.values.resize(std::size(kQuantities));
  for (std::size_t q = 0; q < std::size(kQuantities); ++q) {
    const std::string name = kQuantities[q].ref_column;
    const std::vector<double>* column = table.Column(name);
    const std::vector<double>* x = table.Column(name + "_X");
    const std::vector<double>* y = table.Column(name + "_Y");
    const std::vector<double>* z = table.Column(name + "_Z");
    if (column == nullptr && x != nullptr && y != nullptr && z != nullptr) {
      // A vector's magnitude from its three components.
      for (std::size_t i = 0; i < x->size(); ++i) {
        sim.values[q].push_back(
            std::sqrt((*x)[i] * (*x)[i] + (*y)[i] * (*y)[i] + (*z)[i] * (*z)[i]) *
            kQuantities[q].ref_scale);
      }
      continue;
    }
    if (column == nullptr) continue;
    sim.values[q].reserve(column->size());
    for (double value : *column) sim.values[q].push_back(value * kQuantities[q].ref_scale);
  }
  sim.thrust_events = ThrustEvents(table, path.string());
  return sim;
}

struct Tolerance {
  double abs = 0.0;
  double rel = 0.0;
};

struct Options {
  std::string rocket6;
  std::string scenario;
  std::string refdir;
  std::string out;
  std::string report;
  std::vector<std::size_t> quantities;  ///< indices into kQuantities
  std::map<std::size_t, Tolerance> tolerances;
  /// Our events (summary.json) that match the reference's thrust events, in time order.
  std::vector<std::string> thrust_events;
  double event_tolerance_s = 0.1;
  double until_s = kInf;  ///< compare samples up to this time only
};

constexpr const char* kUsage =
    "usage: nesc_check --rocket6 PATH --scenario SCENARIO.yaml --refdir DIR --out WORKDIR\n"
    "                  --tolerances name=abs[:rel],... [--quantities a,b,c] [--report FILE]\n"
    "  --rocket6     the rocket6 executable; runs `rocket6 run SCENARIO --out WORKDIR/run`\n"
    "  --scenario    scenario file of the check case\n"
    "  --refdir      reference directory holding Atmos_NN_sim_KK.csv (exit 77 if absent)\n"
    "  --out         working directory for the run and its log\n"
    "  --quantities  quantities to compare (default alt_m,lat_deg,lon_deg,vn_mps,ve_mps,\n"
    "                vd_mps,psi_deg,theta_deg,phi_deg,p_degps,q_degps,r_degps)\n"
    "  --tolerances  envelope widening of every compared quantity, our units; rel defaults\n"
    "                to 0 if omitted (the tests take them from scenarios/nesc/checks.json)\n"
    "  --thrust-events  our summary.json events, in order, to compare with the instants the\n"
    "                reference's specific force jumps (a motor stops or starts)\n"
    "  --event-tolerance  allowed difference of those instants, s (default 0.1)\n"
    "  --until       compare the samples up to this time (s) only\n"
    "  --report      write the result as JSON\n"
    "exit status: 0 pass, 1 fail, 2 bad usage, 77 reference data not found\n";

std::vector<std::size_t> ParseQuantities(std::string_view list) {
  std::vector<std::size_t> indices;
  for (const std::string& item : Split(list, ',')) {
    const std::string_view name = Trim(item);
    if (name.empty()) continue;
    const QuantitySpec* spec = FindQuantity(name);
    if (spec == nullptr) {
      throw UsageError(fmt::format("--quantities: unknown quantity '{}' (known: {})", name,
                                   KnownQuantityNames()));
    }
    const std::size_t index = static_cast<std::size_t>(spec - kQuantities);
    if (std::find(indices.begin(), indices.end(), index) == indices.end()) {
      indices.push_back(index);
    }
  }
  if (indices.empty()) throw UsageError("--quantities: empty list");
  return indices;
}

std::map<std::size_t, Tolerance> ParseTolerances(std::string_view list) {
  std::map<std::size_t, Tolerance> tolerances;
  for (const std::string& item : Split(list, ',')) {
    if (Trim(item).empty()) continue;
    const auto equals = item.find('=');
    if (equals == std::string::npos) {
      throw UsageError(fmt::format("--tolerances: '{}' is not name=abs[:rel]", item));
    }
    const std::string_view name = Trim(std::string_view(item).substr(0, equals));
    const QuantitySpec* spec = FindQuantity(name);
    if (spec == nullptr) {
      throw UsageError(fmt::format("--tolerances: unknown quantity '{}' (known: {})", name,
                                   KnownQuantityNames()));
    }
    const std::vector<std::string> numbers = Split(std::string_view(item).substr(equals + 1), ':');
    if (numbers.size() > 2) {
      throw UsageError(fmt::format("--tolerances: '{}' is not name=abs[:rel]", item));
    }
    Tolerance tolerance;
    const std::optional<double> abs = ParseDouble(numbers[0]);
    const std::optional<double> rel =
        numbers.size() == 2 ? ParseDouble(numbers[1]) : std::optional<double>(0.0);
    if (!abs || !rel || !std::isfinite(*abs) || !std::isfinite(*rel) || *abs < 0.0 || *rel < 0.0) {
      throw UsageError(
          fmt::format("--tolerances: '{}': abs and rel must be finite numbers >= 0", item));
    }
    tolerance.abs = *abs;
    tolerance.rel = *rel;
    tolerances[static_cast<std::size_t>(spec - kQuantities)] = tolerance;
  }
  return tolerances;
}

/// Returns nullopt for --help.
std::optional<Options> ParseCommandLine(int argc, char** argv) {
  Options options;
  std::string quantities = kDefaultQuantities;
  std::string tolerances;
  std::string thrust_events;
  std::string event_tolerance;
  std::string until;
  const std::map<std::string, std::string*> targets = {
      {"--thrust-events", &thrust_events},
      {"--event-tolerance", &event_tolerance},
      {"--until", &until},
      {"--rocket6", &options.rocket6},
      {"--scenario", &options.scenario},
      {"--refdir", &options.refdir},
      {"--out", &options.out},
      {"--report", &options.report},
      {"--quantities", &quantities},
      {"--tolerances", &tolerances},
  };
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") return std::nullopt;
    std::string value;
    bool has_value = false;
    if (const auto equals = arg.find('='); arg.rfind("--", 0) == 0 && equals != std::string::npos) {
      value = arg.substr(equals + 1);
      arg = arg.substr(0, equals);
      has_value = true;
    }
    const auto target = targets.find(arg);
    if (target == targets.end()) throw UsageError(fmt::format("unknown argument '{}'", argv[i]));
    if (!has_value) {
      if (i + 1 >= argc) throw UsageError(fmt::format("{} needs a value", arg));
      value = argv[++i];
    }
    *target->second = value;
  }
  for (const auto& [name, target] : targets) {
    const bool optional = name == "--report" || name == "--quantities" ||
                          name == "--thrust-events" || name == "--event-tolerance" ||
                          name == "--until";
    if (!optional && target->empty()) throw UsageError(fmt::format("{} is required", name));
  }
  options.quantities = ParseQuantities(quantities);
  options.tolerances = ParseTolerances(tolerances);
  for (std::size_t q : options.quantities) {
    if (options.tolerances.count(q) == 0) {
      throw UsageError(fmt::format("--tolerances: no tolerance for '{}'", kQuantities[q].name));
    }
  }
  for (const std::string& item : Split(thrust_events, ',')) {
    if (!Trim(item).empty()) options.thrust_events.emplace_back(Trim(item));
  }
  if (!until.empty()) {
    const std::optional<double> t = ParseDouble(until);
    if (!t || !std::isfinite(*t)) throw UsageError("--until: expected a time in s");
    options.until_s = *t;
  }
  if (!event_tolerance.empty()) {
    const std::optional<double> tol = ParseDouble(event_tolerance);
    if (!tol || !(*tol >= 0.0)) throw UsageError("--event-tolerance: expected a number >= 0");
    options.event_tolerance_s = *tol;
  }
  return options;
}

/// Quotes a string for /bin/sh.
std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  quoted += "'";
  return quoted;
}

std::string TailOfFile(const fs::path& path, std::size_t max_lines) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
    if (lines.size() > max_lines) lines.pop_front();
  }
  if (lines.empty()) return "  (log is empty)\n";
  std::string tail;
  for (const std::string& l : lines) tail += "  | " + l + "\n";
  return tail;
}

/// Runs `rocket6 run SCENARIO --out RUN_DIR`, output to LOG; throws CheckError on failure.
void RunRocket6(const Options& options, const fs::path& run_dir, const fs::path& log) {
  std::error_code error;
  fs::create_directories(run_dir, error);
  if (error) {
    throw CheckError(fmt::format("cannot create {}: {}", run_dir.string(), error.message()));
  }
  fs::remove(run_dir / "trajectory.csv", error);
  const std::string command = fmt::format("{} run {} --out {} > {} 2>&1",
                                          ShellQuote(options.rocket6), ShellQuote(options.scenario),
                                          ShellQuote(run_dir.string()), ShellQuote(log.string()));
  fmt::print("running: {}\n", command);
  std::fflush(stdout);
  const int status = std::system(command.c_str());
  if (status == -1) throw CheckError(fmt::format("cannot start a shell for: {}", command));
  std::string what;
  if (WIFEXITED(status)) {
    if (WEXITSTATUS(status) == 0) return;
    what = fmt::format("exited with status {}", WEXITSTATUS(status));
    if (WEXITSTATUS(status) == 127) what += " (command not found?)";
  } else if (WIFSIGNALED(status)) {
    what = fmt::format("was killed by signal {}", WTERMSIG(status));
  } else {
    what = fmt::format("ended with wait status {}", status);
  }
  throw CheckError(
      fmt::format("rocket6 {}; last lines of {}:\n{}", what, log.string(), TailOfFile(log, 30)));
}

/// Comparison result of one quantity over the whole run.
struct QuantityResult {
  std::size_t quantity = 0;
  Tolerance tolerance;
  int sims = 0;            ///< reference sims that have the column
  long samples = 0;        ///< our samples compared
  long skipped = 0;        ///< our samples skipped for gimbal lock
  long violations = 0;     ///< samples outside the widened envelope
  double max_outside = 0;  ///< largest distance outside the widened envelope
  double max_outside_time_s = kNaN;
  double max_outside_ours = kNaN;  ///< our value, envelope and widening at max_outside
  double max_outside_lo = kNaN;
  double max_outside_hi = kNaN;
  double max_outside_tol = kNaN;
  double max_nearest = kNaN;  ///< max over time of min over sims of |ours - sim|
  double max_nearest_time_s = kNaN;
  double max_nearest_width = kNaN;  ///< envelope width (max - min, unwidened) at that time
  std::string max_nearest_sim;
};

struct CheckResult {
  std::string case_name;
  std::vector<std::string> sim_names;
  std::vector<QuantityResult> quantities;
  std::vector<std::string> failures;  ///< one line each; empty when passed
  struct EventRow {
    std::string name;
    double ours_s = kNaN, reference_s = kNaN;
    std::string sim;
  };
  std::vector<EventRow> events;
  double ours_start_s = kNaN;
  double ours_end_s = kNaN;
  double ref_start_s = kNaN;
  double ref_end_s = kNaN;
};

bool IsPsiOrPhi(std::size_t quantity) {
  const std::string_view name = kQuantities[quantity].name;
  return name == "psi_deg" || name == "phi_deg";
}

double MedianStep(const std::vector<double>& time) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < time.size(); ++i) steps.push_back(time[i] - time[i - 1]);
  if (steps.empty()) return 0.0;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

void Compare(const Options& options, const CsvTable& ours, const std::vector<ReferenceSim>& sims,
             CheckResult& result) {
  const std::vector<double>& time = TimeColumn(ours, "time_s");
  double ref_start = kInf;
  double ref_end = -kInf;
  double ref_step = 0.0;
  for (const ReferenceSim& sim : sims) {
    ref_start = std::min(ref_start, sim.Start());
    ref_end = std::max(ref_end, sim.End());
    ref_step = std::max(ref_step, MedianStep(sim.time_s));
  }
  result.ours_start_s = time.front();
  result.ours_end_s = time.back();
  result.ref_start_s = ref_start;
  result.ref_end_s = ref_end;

  // A run that stops early would otherwise pass on the part it did cover.
  const double allowed_gap = ref_step + kTimeSlack_s;
  if (time.front() > ref_start + allowed_gap || time.back() < ref_end - allowed_gap) {
    result.failures.push_back(fmt::format(
        "our trajectory covers t = [{:.6g}, {:.6g}] s but the references span [{:.6g}, {:.6g}] s",
        time.front(), time.back(), ref_start, ref_end));
  }

  // Gimbal lock flags from our pitch and every reference sim's pitch.
  const std::size_t theta_index = static_cast<std::size_t>(FindQuantity("theta_deg") - kQuantities);
  const std::vector<double>* our_theta = ours.Column("theta_deg");
  std::vector<bool> gimbal_lock(time.size(), false);
  for (std::size_t i = 0; i < time.size(); ++i) {
    bool locked = our_theta != nullptr && std::abs((*our_theta)[i]) > kGimbalLockPitch_deg;
    for (const ReferenceSim& sim : sims) {
      const std::optional<double> theta = sim.At(theta_index, time[i], true);
      if (theta && std::abs(WrapDeg180(*theta)) > kGimbalLockPitch_deg) locked = true;
    }
    gimbal_lock[i] = locked;
  }

  for (std::size_t q : options.quantities) {
    const QuantitySpec& spec = kQuantities[q];
    QuantityResult r;
    r.quantity = q;
    r.tolerance = options.tolerances.at(q);
    for (const ReferenceSim& sim : sims) r.sims += sim.Has(q) ? 1 : 0;

    const std::vector<double>* column = ours.Column(spec.name);
    if (column == nullptr) {
      result.failures.push_back(
          fmt::format("{}: {} has no column '{}'", spec.name, ours.path, spec.name));
      result.quantities.push_back(r);
      continue;
    }
    std::vector<std::pair<double, std::size_t>> refs;  // (value, sim index)
    for (std::size_t i = 0; i < time.size(); ++i) {
      const double t = time[i];
      if (t < ref_start - kTimeSlack_s || t > ref_end + kTimeSlack_s) continue;
      if (t > options.until_s + kTimeSlack_s) continue;
      refs.clear();
      for (std::size_t k = 0; k < sims.size(); ++k) {
        if (const std::optional<double> value = sims[k].At(q, t, spec.is_angle)) {
          refs.emplace_back(*value, k);
        }
      }
      if (refs.empty()) continue;
      if (IsPsiOrPhi(q) && gimbal_lock[i]) {
        ++r.skipped;
        continue;
      }
      ++r.samples;

      // Envelope; for angles, every sim is first moved to within 180 deg of the first one.
      const double anchor = refs.front().first;
      double lo = kInf;
      double hi = -kInf;
      for (const auto& [value, k] : refs) {
        const double v = spec.is_angle ? anchor + WrapDeg180(value - anchor) : value;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      const double tol = r.tolerance.abs + r.tolerance.rel * std::max(std::abs(lo), std::abs(hi));
      const double raw = (*column)[i];
      const double mid = 0.5 * (lo + hi);
      const double value = spec.is_angle ? mid + WrapDeg180(raw - mid) : raw;

      double outside = kInf;
      if (std::isfinite(raw)) outside = std::max({lo - tol - value, value - hi - tol, 0.0});
      if (outside > 0.0) {
        ++r.violations;
        if (outside > r.max_outside) {
          r.max_outside = outside;
          r.max_outside_time_s = t;
          r.max_outside_ours = raw;
          r.max_outside_lo = lo;
          r.max_outside_hi = hi;
          r.max_outside_tol = tol;
        }
      }

      double nearest = kInf;
      std::size_t nearest_sim = refs.front().second;
      if (std::isfinite(raw)) {
        for (const auto& [ref_value, k] : refs) {
          const double diff =
              std::abs(spec.is_angle ? WrapDeg180(raw - ref_value) : raw - ref_value);
          if (diff < nearest) {
            nearest = diff;
            nearest_sim = k;
          }
        }
      }
      if (std::isnan(r.max_nearest) || nearest > r.max_nearest) {
        r.max_nearest = nearest;
        r.max_nearest_time_s = t;
        r.max_nearest_width = hi - lo;
        r.max_nearest_sim = sims[nearest_sim].name;
      }
    }

    if (r.samples == 0) {
      result.failures.push_back(
          fmt::format("{}: nothing compared ({} reference sims have '{}', {} samples skipped)",
                      spec.name, r.sims, spec.ref_column, r.skipped));
    } else if (r.violations > 0) {
      result.failures.push_back(fmt::format(
          "{}: {} of {} samples outside the envelope; worst at t = {:.6g} s: ours {:.10g} {}, "
          "envelope [{:.10g}, {:.10g}] widened by {:.3g}, outside by {:.4g} {}",
          spec.name, r.violations, r.samples, r.max_outside_time_s, r.max_outside_ours, spec.unit,
          r.max_outside_lo, r.max_outside_hi, r.max_outside_tol, r.max_outside, spec.unit));
    }
    result.quantities.push_back(r);
  }
}

/// Our events (summary.json) against each reference sim's thrust events, in order.
void CompareEvents(const Options& options, const fs::path& summary,
                   const std::vector<ReferenceSim>& sims, CheckResult& result) {
  if (options.thrust_events.empty()) return;
  std::ifstream in(summary);
  if (!in) throw CheckError(fmt::format("cannot open {}", summary.string()));
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw CheckError(fmt::format("{}: {}", summary.string(), e.what()));
  }
  for (const ReferenceSim& sim : sims) {
    for (std::size_t i = 0; i < options.thrust_events.size(); ++i) {
      const std::string& name = options.thrust_events[i];
      CheckResult::EventRow row{name, kNaN, kNaN, sim.name};
      for (const auto& ev : j.value("events", nlohmann::json::array())) {
        if (ev.value("name", "") == name) row.ours_s = ev.value("time_s", kNaN);
      }
      if (i < sim.thrust_events.size()) row.reference_s = sim.thrust_events[i];
      if (std::isnan(row.ours_s)) {
        result.failures.push_back(fmt::format("event {}: not in {}", name, summary.string()));
      } else if (std::isnan(row.reference_s)) {
        result.failures.push_back(fmt::format("event {}: {} shows only {} thrust events", name,
                                              sim.name, sim.thrust_events.size()));
      } else if (std::abs(row.ours_s - row.reference_s) > options.event_tolerance_s) {
        result.failures.push_back(
            fmt::format("event {}: ours at {:.4f} s, {} at {:.4f} s, more "
                        "than {} s apart",
                        name, row.ours_s, sim.name, row.reference_s, options.event_tolerance_s));
      }
      result.events.push_back(row);
    }
  }
}

std::string Num(double value, const char* format = "{:.4g}") {
  if (std::isnan(value)) return "-";
  return fmt::format(fmt::runtime(format), value);
}

void PrintTable(const CheckResult& result) {
  fmt::print(
      "\nNESC check case {}: reference sims {} ; ours t = [{}, {}] s, references [{}, {}] s\n",
      result.case_name, fmt::join(result.sim_names, " "), Num(result.ours_start_s),
      Num(result.ours_end_s), Num(result.ref_start_s), Num(result.ref_end_s));
  constexpr const char* kRow =
      "{:<10} {:<6} {:>15} {:>4} {:>7} {:>5} {:>5} {:>11} {:>6} {:>18} {:>6} {:>6} {:>10}\n";
  fmt::print(fmt::runtime(kRow), "quantity", "unit", "tol abs:rel", "sims", "samples", "skip",
             "viol", "max outside", "at t", "max |ours-nearest|", "at t", "sim", "env width");
  for (const QuantityResult& r : result.quantities) {
    const QuantitySpec& spec = kQuantities[r.quantity];
    const std::string tol = fmt::format("{}:{}", r.tolerance.abs, r.tolerance.rel);
    fmt::print(fmt::runtime(kRow), spec.name, spec.unit, tol, r.sims, r.samples, r.skipped,
               r.violations, Num(r.max_outside), Num(r.max_outside_time_s, "{:.2f}"),
               Num(r.max_nearest), Num(r.max_nearest_time_s, "{:.2f}"),
               r.max_nearest_sim.empty() ? "-" : r.max_nearest_sim, Num(r.max_nearest_width));
  }
  fmt::print(
      "(max outside: distance beyond [min, max] of the sims widened by abs + rel*max|env|;\n"
      " max |ours-nearest|: at each time the smallest |ours - sim|, largest over time)\n\n");
  if (!result.events.empty()) {
    fmt::print("{:<16} {:>12} {:>12} {:>10} {:>7}\n", "event", "ours s", "reference s", "diff s",
               "sim");
    for (const auto& e : result.events) {
      fmt::print("{:<16} {:>12} {:>12} {:>10} {:>7}\n", e.name, Num(e.ours_s, "{:.4f}"),
                 Num(e.reference_s, "{:.4f}"), Num(e.ours_s - e.reference_s, "{:.4f}"), e.sim);
    }
    fmt::print("(reference: where its specific force jumps, from its inertial velocity)\n\n");
  }
}

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  return fmt::format("{}", value);  // shortest form that reads back exactly
}

/// Writes the report; `status` is "pass", "fail" or "skip", `error` a reason for no comparison.
void WriteReport(const std::string& path, const Options& options, const CheckResult& result,
                 std::string_view status, std::string_view error) {
  if (path.empty()) return;
  std::error_code ec;
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  std::ofstream out(path);
  if (!out) {
    fmt::print(stderr, "nesc_check: cannot write report {}\n", path);
    return;
  }
  std::string json = "{\n";
  json += fmt::format("  \"case\": {},\n", JsonString(result.case_name));
  json += fmt::format("  \"status\": {},\n", JsonString(status));
  json += fmt::format("  \"passed\": {},\n", status == "pass" ? "true" : "false");
  json += fmt::format("  \"scenario\": {},\n", JsonString(options.scenario));
  json += fmt::format("  \"refdir\": {},\n", JsonString(options.refdir));
  if (!error.empty()) json += fmt::format("  \"error\": {},\n", JsonString(error));
  std::vector<std::string> names;
  for (const std::string& name : result.sim_names) names.push_back(JsonString(name));
  json += fmt::format("  \"reference_sims\": [{}],\n", fmt::join(names, ", "));
  json += fmt::format("  \"ours_time_span_s\": [{}, {}],\n", JsonNumber(result.ours_start_s),
                      JsonNumber(result.ours_end_s));
  json += fmt::format("  \"reference_time_span_s\": [{}, {}],\n", JsonNumber(result.ref_start_s),
                      JsonNumber(result.ref_end_s));
  std::vector<std::string> failures;
  for (const std::string& failure : result.failures) failures.push_back(JsonString(failure));
  json += fmt::format("  \"failures\": [{}],\n", fmt::join(failures, ", "));
  std::vector<std::string> events;
  for (const auto& e : result.events) {
    events.push_back(fmt::format(
        "{{\"name\": {}, \"ours_s\": {}, \"reference_s\": {}, \"sim\": {}}}", JsonString(e.name),
        JsonNumber(e.ours_s), JsonNumber(e.reference_s), JsonString(e.sim)));
  }
  json += fmt::format("  \"events\": [{}],\n", fmt::join(events, ", "));
  json += "  \"quantities\": {";
  for (std::size_t i = 0; i < result.quantities.size(); ++i) {
    const QuantityResult& r = result.quantities[i];
    const QuantitySpec& spec = kQuantities[r.quantity];
    json += i == 0 ? "\n" : ",\n";
    json += fmt::format("    {}: {{", JsonString(spec.name));
    json += fmt::format("\"unit\": {}, ", JsonString(spec.unit));
    json += fmt::format("\"max_diff_to_nearest\": {}, ", JsonNumber(r.max_nearest));
    json += fmt::format("\"time_s\": {}, ", JsonNumber(r.max_nearest_time_s));
    json += fmt::format("\"nearest_sim\": {}, ", JsonString(r.max_nearest_sim));
    json += fmt::format("\"envelope_width\": {}, ", JsonNumber(r.max_nearest_width));
    json += fmt::format("\"violations\": {}, ", r.violations);
    json += fmt::format("\"samples\": {}, ", r.samples);
    json += fmt::format("\"skipped\": {}, ", r.skipped);
    json += fmt::format("\"sims\": {}, ", r.sims);
    json += fmt::format("\"max_outside\": {}, ", JsonNumber(r.max_outside));
    json += fmt::format("\"max_outside_time_s\": {}, ", JsonNumber(r.max_outside_time_s));
    json += fmt::format("\"tol_abs\": {}, ", JsonNumber(r.tolerance.abs));
    json += fmt::format("\"tol_rel\": {}}}", JsonNumber(r.tolerance.rel));
  }
  json += result.quantities.empty() ? "}\n}\n" : "\n  }\n}\n";
  out << json;
}

std::string CaseName(const std::string& refdir) {
  fs::path path = fs::path(refdir).lexically_normal();
  if (path.filename().empty()) path = path.parent_path();
  return path.filename().string();
}

int Run(int argc, char** argv) {
  std::optional<Options> parsed;
  try {
    parsed = ParseCommandLine(argc, argv);
  } catch (const UsageError& error) {
    fmt::print(stderr, "nesc_check: {}\n{}", error.what(), kUsage);
    return kExitUsage;
  }
  if (!parsed) {
    fmt::print("{}", kUsage);
    return kExitPass;
  }
  const Options& options = *parsed;
  CheckResult result;
  result.case_name = CaseName(options.refdir);

  const std::vector<fs::path> ref_files = FindReferenceFiles(options.refdir);
  if (ref_files.empty()) {
    fmt::print("SKIP: NESC reference data not found at {} (needs ../shared)\n", options.refdir);
    WriteReport(options.report, options, result, "skip", "reference data not found");
    return kExitSkip;
  }

  try {
    std::vector<ReferenceSim> sims;
    for (const fs::path& file : ref_files) {
      sims.push_back(LoadReferenceSim(file));
      result.sim_names.push_back(sims.back().name);
    }
    const fs::path out_dir(options.out);
    const fs::path run_dir = out_dir / "run";
    // The run directory is this check's own scratch: start it afresh (a directory left by an
    // older rocket6, without the outputs' marker, would be refused as foreign).
    fs::remove_all(run_dir);
    RunRocket6(options, run_dir, out_dir / "rocket6.log");
    const CsvTable ours = ReadCsv(run_dir / "trajectory.csv");
    Compare(options, ours, sims, result);
    CompareEvents(options, run_dir / "summary.json", sims, result);
  } catch (const CheckError& error) {
    fmt::print("FAIL: {}: {}\n", result.case_name, error.what());
    WriteReport(options.report, options, result, "fail", error.what());
    return kExitFail;
  }

  PrintTable(result);
  if (result.failures.empty()) {
    fmt::print("PASS: {}: all compared samples inside the reference envelope\n", result.case_name);
    WriteReport(options.report, options, result, "pass", "");
    return kExitPass;
  }
  // Worst violation first: the one farthest outside relative to its widening.
  const QuantityResult* worst = nullptr;
  double worst_severity = -1.0;
  for (const QuantityResult& r : result.quantities) {
    if (r.violations == 0) continue;
    const double severity = r.max_outside / std::max(r.max_outside_tol, 1e-300);
    if (severity > worst_severity) {
      worst_severity = severity;
      worst = &r;
    }
  }
  if (worst != nullptr) {
    const QuantitySpec& spec = kQuantities[worst->quantity];
    fmt::print(
        "FAIL: {}: worst violation {} at t = {:.6g} s: ours {:.10g} {}, envelope [{:.10g}, "
        "{:.10g}] widened by {:.3g}, outside by {:.4g} {}\n",
        result.case_name, spec.name, worst->max_outside_time_s, worst->max_outside_ours, spec.unit,
        worst->max_outside_lo, worst->max_outside_hi, worst->max_outside_tol, worst->max_outside,
        spec.unit);
  } else {
    fmt::print("FAIL: {}: {}\n", result.case_name, result.failures.front());
  }
  for (const std::string& failure : result.failures) fmt::print("  {}\n", failure);
  WriteReport(options.report, options, result, "fail", "");
  return kExitFail;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& error) {
    fmt::print(stderr, "nesc_check: internal error: {}\n", error.what());
    return kExitFail;
  }
}
