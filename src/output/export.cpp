#include "output/export.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string_view>

#include "config/text_file.hpp"
#include "core/error.hpp"
#include "output/output_place.hpp"
#include "scenario/scenario_loader.hpp"

namespace rocket6::output {
namespace fs = std::filesystem;
namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct Event {
  std::string name;
  double time_s = 0.0;
  std::string sequence;  ///< the sequence entry it stands for (summary.json's; empty: none)
};

// ", sequence entry NAME" for an event a sequence entry stands for, else nothing.
std::string SequenceNote(const Event& e) {
  return e.sequence.empty() ? std::string() : ", sequence entry " + e.sequence;
}

// The columns an export reads, checked at once with the file's own message for a missing one.
struct Track {
  std::vector<double> t, lat, lon, alt;
  std::optional<std::vector<double>> psi, theta, phi;  ///< absent: no CZML orientation
};

// Opens a file rocket6 wrote itself for reading, refusing anything but a regular file without
// blocking (O_NONBLOCK: a FIFO in its place would wait for a writer forever).
std::FILE* OpenOwnFile(const std::string& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    throw core::InputError({file, 0, 0, ""},
                           fmt::format("cannot read it: {}", std::strerror(errno)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw core::InputError({file, 0, 0, ""},
                           "is not a regular file: export reads only regular "
                           "files");
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::FILE* f = ::fdopen(fd, "r");
  if (f == nullptr) ::close(fd);
  return f;
}

// The columns an export reads, streamed line by line from rocket6's own trajectory.csv: it has
// no size limit (a long run's file is hundreds of MB, beyond the 64 MiB that ReadNumericCsv
// allows a user's table), and only the seven columns used are kept (56 bytes a row).
Track ReadTrack(const std::string& file) {
  std::FILE* f = OpenOwnFile(file);
  if (f == nullptr) throw core::InputError({file, 0, 0, ""}, "cannot read it");
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, &std::fclose);
  char* buffer = nullptr;
  std::size_t capacity = 0;
  const std::unique_ptr<char*, void (*)(char**)> freer(&buffer, [](char** b) { std::free(*b); });
  const auto next_line = [&](std::string_view& line) {
    const ssize_t n = ::getline(&buffer, &capacity, f);
    if (n < 0) return false;
    line = std::string_view(buffer, static_cast<std::size_t>(n));
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
    return true;
  };
  const auto split = [](std::string_view line, std::vector<std::string_view>& fields) {
    fields.clear();
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(line.substr(start, comma == line.npos ? line.npos : comma - start));
      if (comma == line.npos) return;
      start = comma + 1;
    }
  };
  std::string_view line;
  std::vector<std::string_view> fields;
  if (!next_line(line)) throw core::InputError({file, 0, 0, ""}, "empty: no header line");
  split(line, fields);
  const std::vector<std::string> header(fields.begin(), fields.end());
  const auto column = [&](const char* name) -> std::optional<std::size_t> {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) return std::nullopt;
    return static_cast<std::size_t>(it - header.begin());
  };
  std::vector<std::size_t> need;
  for (const char* name : {"time_s", "lat_deg", "lon_deg", "alt_m"}) {
    const auto c = column(name);
    if (!c) {
      throw core::InputError({file, 1, 0, name},
                             "no such column (an export needs time_s, lat_deg, lon_deg, alt_m)");
    }
    need.push_back(*c);
  }
  const auto psi = column("psi_deg"), theta = column("theta_deg"), phi = column("phi_deg");
  const bool attitude = psi && theta && phi;
  if (attitude) need.insert(need.end(), {*psi, *theta, *phi});
  Track k;
  std::vector<double>* const into[] = {&k.t, &k.lat, &k.lon, &k.alt, nullptr, nullptr, nullptr};
  std::vector<double> psis, thetas, phis;
  std::vector<double>* const attitude_into[] = {&psis, &thetas, &phis};
  for (int line_no = 2; next_line(line); ++line_no) {
    if (line.empty()) continue;
    split(line, fields);
    if (fields.size() != header.size()) {
      throw core::InputError({file, line_no, 0, ""}, fmt::format("expected {} fields, got {}",
                                                                 header.size(), fields.size()));
    }
    for (std::size_t i = 0; i < need.size(); ++i) {
      const std::string_view field = fields[need[i]];
      double v = 0.0;
      const auto [ptr, ec] = std::from_chars(field.data(), field.data() + field.size(), v);
      if (ec != std::errc() || ptr != field.data() + field.size() || !std::isfinite(v)) {
        throw core::InputError({file, line_no, 0, header[need[i]]},
                               fmt::format("'{}' is not a finite number", field));
      }
      (i < 4 ? into[i] : attitude_into[i - 4])->push_back(v);
    }
  }
  if (k.t.empty()) throw core::InputError({file, 0, 0, ""}, "no rows to export");
  if (attitude) {
    k.psi = std::move(psis);
    k.theta = std::move(thetas);
    k.phi = std::move(phis);
  }
  return k;
}

// initial.epoch_utc of the run's scenario_effective.yaml: the CZML's clock starts there. A run
// without it keeps J2000's noon (export.hpp's kCzmlEpoch).
std::optional<scenario::UtcTime> ReadEpoch(const fs::path& effective) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(effective, ec))) return std::nullopt;
  const std::optional<std::string> text = config::ReadFileBytes(effective.string());
  if (!text) return std::nullopt;
  YAML::Node root;
  try {
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    throw core::InputError({effective.string(), e.mark.line + 1, e.mark.column + 1, ""},
                           fmt::format("not valid YAML ({})", e.msg));
  }
  if (!root.IsMap() || !root["initial"] || !root["initial"].IsMap()) return std::nullopt;
  const YAML::Node epoch = root["initial"]["epoch_utc"];
  if (!epoch) return std::nullopt;
  const std::optional<scenario::UtcTime> t =
      epoch.IsScalar() ? scenario::ParseUtc(epoch.Scalar()) : std::nullopt;
  if (!t) {
    throw core::InputError(
        {effective.string(), epoch.Mark().line + 1, epoch.Mark().column + 1, "initial.epoch_utc"},
        "is no UTC time (expected YYYY-MM-DDTHH:MM:SSZ)");
  }
  return t;
}

// The events of summary.json but the run's start and end time, which are no place.
std::vector<Event> ReadEvents(const fs::path& summary) {
  std::vector<Event> events;
  const std::optional<std::string> text = config::ReadFileBytes(summary.string());
  if (!text) return events;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    throw core::InputError({summary.string(), 0, 0, ""},
                           fmt::format("not valid JSON ({})", e.what()));
  }
  if (!j.is_object() || !j.contains("events") || !j["events"].is_array()) return events;
  for (const auto& e : j["events"]) {
    if (!e.is_object() || !e.contains("name") || !e.contains("time_s") || !e["name"].is_string() ||
        !e["time_s"].is_number()) {
      continue;
    }
    const auto name = e["name"].get<std::string>();
    if (name == "start" || name == "end_time") continue;
    const bool labelled = e.contains("sequence") && e["sequence"].is_string();
    events.push_back(
        {name, e["time_s"].get<double>(), labelled ? e["sequence"].get<std::string>() : ""});
  }
  return events;
}

// Linear interpolation of a column at time t (held at the ends).
double At(const std::vector<double>& t, const std::vector<double>& v, double time) {
  if (time <= t.front()) return v.front();
  if (time >= t.back()) return v.back();
  const auto i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
  const double w = (time - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}

// Text as XML 1.0 character data: the five markup characters escaped, and the control
// characters XML 1.0 does not allow at all (even as references) written as visible \xNN, so
// that an event name with one still gives a well-formed file.
std::string XmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        if (u < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += fmt::format("\\x{:02x}", u);
        } else {
          out += c;
        }
    }
  }
  return out;
}

// Days since 1970-01-01 of a Gregorian date, and back (H. Hinnant's civil calendar
// algorithms, http://howardhinnant.github.io/date_algorithms.html).
int64_t DaysFromCivil(int64_t y, int64_t m, int64_t d) {
  y -= m <= 2 ? 1 : 0;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const int64_t yoe = y - era * 400;
  const int64_t doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

void CivilFromDays(int64_t z, int64_t& y, int64_t& m, int64_t& d) {
  z += 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const int64_t doe = z - era * 146097;
  const int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const int64_t mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp + (mp < 10 ? 3 : -9);
  y = yoe + era * 400 + (m <= 2 ? 1 : 0);
}

// The ISO 8601 time `s` seconds after `epoch` (a leap second of the epoch is counted as 60 s of
// its minute, as the sequence of UTC seconds of the run is not known here).
std::string IsoTime(const scenario::UtcTime& epoch, double s) {
  const double total = static_cast<double>(epoch.hour) * 3600.0 +
                       static_cast<double>(epoch.minute) * 60.0 + epoch.second + s;
  const auto day = static_cast<int64_t>(std::floor(total / 86400.0));
  double in_day = total - 86400.0 * static_cast<double>(day);
  // Rounded to the millisecond written, so that 59.9996 s does not print as 60.000.
  in_day = std::round(in_day * 1000.0) / 1000.0;
  int64_t carry = 0;
  if (in_day >= 86400.0) {
    in_day -= 86400.0;
    carry = 1;
  }
  int64_t y = 0, m = 0, d = 0;
  CivilFromDays(DaysFromCivil(epoch.year, epoch.month, epoch.day) + day + carry, y, m, d);
  const auto h = static_cast<int64_t>(in_day / 3600.0);
  const auto mi = static_cast<int64_t>((in_day - 3600.0 * static_cast<double>(h)) / 60.0);
  const double sec = in_day - 3600.0 * static_cast<double>(h) - 60.0 * static_cast<double>(mi);
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:06.3f}Z", y, m, d, h, mi, sec);
}

std::string Kml(const std::string& name, const Track& k, const std::vector<Event>& events) {
  std::string s = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n  <name>{}</name>\n"
      "  <Style id=\"path\"><LineStyle><color>ff0000ff</color><width>2</width></LineStyle>"
      "<PolyStyle><color>400000ff</color></PolyStyle></Style>\n"
      "  <Placemark>\n    <name>trajectory</name>\n    <styleUrl>#path</styleUrl>\n"
      "    <LineString>\n      <extrude>1</extrude>\n      <tessellate>0</tessellate>\n"
      "      <altitudeMode>absolute</altitudeMode>\n      <coordinates>\n",
      XmlEscape(name));
  for (std::size_t i = 0; i < k.t.size(); ++i) {
    s += fmt::format("        {},{},{}\n", k.lon[i], k.lat[i], k.alt[i]);
  }
  s += "      </coordinates>\n    </LineString>\n  </Placemark>\n";
  for (const auto& e : events) {
    s += fmt::format(
        "  <Placemark>\n    <name>{}</name>\n    <description>t = {} s{}</description>\n"
        "    <Point>\n      <altitudeMode>absolute</altitudeMode>\n"
        "      <coordinates>{},{},{}</coordinates>\n    </Point>\n  </Placemark>\n",
        XmlEscape(e.name), e.time_s, XmlEscape(SequenceNote(e)), At(k.t, k.lon, e.time_s),
        At(k.t, k.lat, e.time_s), At(k.t, k.alt, e.time_s));
  }
  return s + "</Document>\n</kml>\n";
}

// The rotation from body axes to the Earth-fixed frame, the quaternion of the DCM T_EB =
// T_ED T_DB, with T_BD the 3-2-1 Euler rotation (psi, theta, phi) and T_DE the geodetic local
// level (NED) at lat, lon. trajectory.csv records no quaternion: its angles give T_BD back at
// every pitch, the pad's 90 deg included (frames::Euler321FromDcmRecoverable).
Eigen::Quaterniond BodyToEarth(double lat_deg, double lon_deg, double psi_deg, double theta_deg,
                               double phi_deg) {
  const double la = lat_deg * kDegToRad, lo = lon_deg * kDegToRad;
  Eigen::Matrix3d T_DE;
  T_DE << -std::sin(la) * std::cos(lo), -std::sin(la) * std::sin(lo), std::cos(la), -std::sin(lo),
      std::cos(lo), 0.0, -std::cos(la) * std::cos(lo), -std::cos(la) * std::sin(lo), -std::sin(la);
  const Eigen::Matrix3d T_DB = (Eigen::AngleAxisd(psi_deg * kDegToRad, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(theta_deg * kDegToRad, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(phi_deg * kDegToRad, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  return Eigen::Quaterniond(T_DE.transpose() * T_DB).normalized();
}

std::string Czml(const std::string& name, const Track& k, const std::vector<Event>& events,
                 const std::optional<scenario::UtcTime>& epoch_utc) {
  using nlohmann::json;
  // ISO 8601 times: the run's epoch (initial.epoch_utc, else J2000's noon) plus its seconds.
  const double end_s = k.t.back();
  const scenario::UtcTime epoch = epoch_utc.value_or(*scenario::ParseUtc(kCzmlEpoch));
  const std::string epoch_text = epoch_utc ? IsoTime(epoch, 0.0) : std::string(kCzmlEpoch);
  const std::string start = IsoTime(epoch, k.t.front()), end = IsoTime(epoch, end_s);
  json doc = json::array();
  doc.push_back({{"id", "document"},
                 {"name", name},
                 {"version", "1.0"},
                 {"clock",
                  {{"interval", start + "/" + end},
                   {"currentTime", start},
                   {"multiplier", 10},
                   {"range", "LOOP_STOP"},
                   {"step", "SYSTEM_CLOCK_MULTIPLIER"}}}});
  json pos = json::array(), att = json::array();
  Eigen::Quaterniond previous = Eigen::Quaterniond::Identity();
  for (std::size_t i = 0; i < k.t.size(); ++i) {
    pos.insert(pos.end(), {k.t[i], k.lon[i], k.lat[i], k.alt[i]});
    if (!k.psi) continue;
    Eigen::Quaterniond q = BodyToEarth(k.lat[i], k.lon[i], (*k.psi)[i], (*k.theta)[i], (*k.phi)[i]);
    // q and -q are the same attitude: keep the sign continuous so that Cesium interpolates
    // the short way.
    if (i > 0 && q.dot(previous) < 0.0) q.coeffs() = -q.coeffs();
    previous = q;
    att.insert(att.end(), {k.t[i], q.x(), q.y(), q.z(), q.w()});
  }
  json vehicle = {{"id", "vehicle"},
                  {"name", name},
                  {"availability", start + "/" + end},
                  {"position", {{"epoch", epoch_text}, {"cartographicDegrees", pos}}},
                  {"point", {{"pixelSize", 8}, {"color", {{"rgba", {255, 255, 255, 255}}}}}},
                  {"path",
                   {{"width", 2},
                    {"leadTime", 0},
                    {"trailTime", end_s + 1.0},
                    {"material", {{"solidColor", {{"color", {{"rgba", {255, 60, 60, 255}}}}}}}}}}};
  if (k.psi) vehicle["orientation"] = {{"epoch", epoch_text}, {"unitQuaternion", att}};
  doc.push_back(vehicle);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    doc.push_back(
        {{"id", fmt::format("event_{}", i)},
         {"name", e.name},
         {"description", fmt::format("{} at t = {} s{}", e.name, e.time_s, SequenceNote(e))},
         {"position",
          {{"cartographicDegrees",
            {At(k.t, k.lon, e.time_s), At(k.t, k.lat, e.time_s), At(k.t, k.alt, e.time_s)}}}},
         {"point", {{"pixelSize", 6}, {"color", {{"rgba", {255, 200, 0, 255}}}}}},
         {"label",
          {{"text", e.name},
           {"font", "12pt sans-serif"},
           {"pixelOffset", {{"cartesian2", {8, -8}}}}}}});
  }
  return doc.dump(1) + "\n";
}

}  // namespace

std::vector<std::string> ExportRun(const ExportOptions& asked) {
  // Neither format named: both (what a user who gives only the directory wants).
  ExportOptions opt = asked;
  if (!opt.kml && !opt.czml) opt.kml = opt.czml = true;
  const fs::path dir(opt.run_dir);
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) {
    throw core::InputError({opt.run_dir, 0, 0, ""},
                           fs::exists(fs::symlink_status(dir, ec))
                               ? "not a directory (expected a run directory of 'rocket6 run')"
                               : "not found (expected a run directory of 'rocket6 run')");
  }
  // Only into a run's directory (its marker, or written before markers existed its
  // summary.json beside trajectory.csv): export has no --out, so a folder that is not a run's
  // is refused for what it is.
  const std::optional<ResultKind> kind = KindOfDirectory(opt.run_dir);
  if (kind != ResultKind::kRun) {
    throw core::InputError(
        {opt.run_dir, 0, 0, ""},
        kind ? fmt::format("is {}, not a run directory: export writes only into the directory "
                           "of a 'rocket6 run'",
                           KindName(*kind))
             : fmt::format("not a run directory of 'rocket6 run' (it has no marker {} and not "
                           "both trajectory.csv and summary.json): export writes only into a "
                           "run's directory",
                           kMarkerFile));
  }
  // The run's own files are its inputs; the user's files beside them need --overwrite (the
  // exports are written beside them), and a file of an export's name that rocket6 did not
  // write (in a directory older than markers, which had no exports) is never replaced.
  const std::vector<std::string> inputs = {(dir / "trajectory.csv").string(),
                                           (dir / "summary.json").string(),
                                           (dir / "scenario_effective.yaml").string()};
  std::vector<std::string> foreign;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (!OwnsFile(opt.run_dir, ResultKind::kRun, n) && n != "trajectory.kml" &&
        n != "trajectory.czml") {
      foreign.push_back(n);
    }
  }
  std::sort(foreign.begin(), foreign.end());
  if (!foreign.empty() && !opt.overwrite) {
    throw core::InputError(
        {opt.run_dir, 0, 0, ""},
        fmt::format("holds files rocket6 did not write ({}): pass --overwrite to write the "
                    "exports beside them",
                    fmt::join(foreign, ", ")));
  }
  for (const auto& [asked, name] :
       {std::pair{opt.kml, "trajectory.kml"}, std::pair{opt.czml, "trajectory.czml"}}) {
    if (!asked) continue;
    const fs::path target = dir / name;
    if (fs::exists(fs::symlink_status(target, ec)) &&
        !OwnsFile(opt.run_dir, ResultKind::kRun, name)) {
      throw core::InputError({opt.run_dir, 0, 0, ""},
                             fmt::format("holds {}, which rocket6 did not write (the directory "
                                         "has no marker {}): even --overwrite never replaces "
                                         "a file of the user's",
                                         name, kMarkerFile));
    }
    CheckOutputFile(target.string(), inputs, true, "export");
  }
  const Track track = ReadTrack((dir / "trajectory.csv").string());
  const std::vector<Event> events = ReadEvents(dir / "summary.json");
  const std::optional<scenario::UtcTime> epoch =
      opt.czml ? ReadEpoch(dir / "scenario_effective.yaml") : std::nullopt;
  const std::string name = fs::absolute(dir).lexically_normal().filename().string();
  std::vector<std::string> written;
  if (opt.kml) {
    const std::string f = (dir / "trajectory.kml").string();
    config::WriteFileAtomically(f, Kml(name, track, events));
    written.push_back(f);
  }
  if (opt.czml) {
    const std::string f = (dir / "trajectory.czml").string();
    config::WriteFileAtomically(f, Czml(name, track, events, epoch));
    written.push_back(f);
  }
  return written;
}

int ExportCommand(const ExportOptions& options) {
  for (const auto& f : ExportRun(options)) fmt::print("rocket6: wrote {}\n", f);
  return 0;
}

}  // namespace rocket6::output
