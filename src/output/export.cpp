#include "output/export.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "config/csv.hpp"
#include "config/text_file.hpp"
#include "core/error.hpp"
#include "output/output_place.hpp"

namespace rocket6::output {
namespace fs = std::filesystem;
namespace {

constexpr double kDegToRad = M_PI / 180.0;

struct Event {
  std::string name;
  double time_s = 0.0;
};

// The columns an export reads, checked at once with the file's own message for a missing one.
struct Track {
  std::vector<double> t, lat, lon, alt;
  std::optional<std::vector<double>> psi, theta, phi;  ///< absent: no CZML orientation
};

Track ReadTrack(const std::string& file) {
  const config::NumericCsv csv = config::ReadNumericCsv(file);
  if (csv.rows.empty()) throw core::InputError({file, 0, 0, ""}, "no rows to export");
  Track k;
  k.t = csv.Values("time_s");
  k.lat = csv.Values("lat_deg");
  k.lon = csv.Values("lon_deg");
  k.alt = csv.Values("alt_m");
  const auto has = [&](const char* c) {
    return std::find(csv.columns.begin(), csv.columns.end(), c) != csv.columns.end();
  };
  if (has("psi_deg") && has("theta_deg") && has("phi_deg")) {
    k.psi = csv.Values("psi_deg");
    k.theta = csv.Values("theta_deg");
    k.phi = csv.Values("phi_deg");
  }
  return k;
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
    events.push_back({name, e["time_s"].get<double>()});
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

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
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
        out += c;
    }
  }
  return out;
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
        "  <Placemark>\n    <name>{}</name>\n    <description>t = {} s</description>\n"
        "    <Point>\n      <altitudeMode>absolute</altitudeMode>\n"
        "      <coordinates>{},{},{}</coordinates>\n    </Point>\n  </Placemark>\n",
        XmlEscape(e.name), e.time_s, At(k.t, k.lon, e.time_s), At(k.t, k.lat, e.time_s),
        At(k.t, k.alt, e.time_s));
  }
  return s + "</Document>\n</kml>\n";
}

// The rotation from body axes to the Earth-fixed frame: T_EB = T_ED T_DB, with T_BD the 3-2-1
// Euler rotation (psi, theta, phi) and T_DE the geodetic local level (NED) at lat, lon.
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

std::string Czml(const std::string& name, const Track& k, const std::vector<Event>& events) {
  using nlohmann::json;
  // ISO 8601 times: the epoch (J2000's noon) plus the run's seconds; a run of up to 30 days
  // stays in January 2000.
  const double end_s = k.t.back();
  const auto iso = [](double s) {
    const double total = 12.0 * 3600.0 + s;
    const auto day = static_cast<int64_t>(std::floor(total / 86400.0));
    const double in_day = total - 86400.0 * static_cast<double>(day);
    const auto h = static_cast<int64_t>(in_day / 3600.0);
    const auto m = static_cast<int64_t>((in_day - 3600.0 * static_cast<double>(h)) / 60.0);
    const double sec = in_day - 3600.0 * static_cast<double>(h) - 60.0 * static_cast<double>(m);
    return fmt::format("2000-01-{:02d}T{:02d}:{:02d}:{:06.3f}Z", 1 + day, h, m, sec);
  };
  const std::string start = iso(k.t.front()), end = iso(end_s);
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
                  {"position", {{"epoch", kCzmlEpoch}, {"cartographicDegrees", pos}}},
                  {"point", {{"pixelSize", 8}, {"color", {{"rgba", {255, 255, 255, 255}}}}}},
                  {"path",
                   {{"width", 2},
                    {"leadTime", 0},
                    {"trailTime", end_s + 1.0},
                    {"material", {{"solidColor", {{"color", {{"rgba", {255, 60, 60, 255}}}}}}}}}}};
  if (k.psi) vehicle["orientation"] = {{"epoch", kCzmlEpoch}, {"unitQuaternion", att}};
  doc.push_back(vehicle);
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    doc.push_back(
        {{"id", fmt::format("event_{}", i)},
         {"name", e.name},
         {"description", fmt::format("{} at t = {} s", e.name, e.time_s)},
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

std::vector<std::string> ExportRun(const ExportOptions& opt) {
  const fs::path dir(opt.run_dir);
  if (!opt.kml && !opt.czml) {
    throw core::InputError({"export", 0, 0, ""}, "nothing to export: give --kml, --czml or both");
  }
  std::error_code ec;
  if (!fs::is_directory(dir, ec) || !fs::exists(dir / "trajectory.csv", ec)) {
    throw core::InputError({opt.run_dir, 0, 0, ""},
                           "not a run directory of 'rocket6 run' (no trajectory.csv)");
  }
  // The rules of every result: only into a run's directory, the user's files kept.
  CheckResultDirectory(opt.run_dir, ResultKind::kRun, {}, opt.overwrite);
  // A run directory of a rocket6 older than its marker had no exports: a file of an export's
  // name there is the user's.
  if (!fs::exists(dir / kMarkerFile, ec)) {
    for (const auto& [asked, name] :
         {std::pair{opt.kml, "trajectory.kml"}, std::pair{opt.czml, "trajectory.czml"}}) {
      if (asked && fs::exists(fs::symlink_status(dir / name, ec))) {
        throw core::InputError({opt.run_dir, 0, 0, ""},
                               fmt::format("holds {}, which rocket6 did not write (the directory "
                                           "has no marker {}): even --overwrite never replaces "
                                           "a file of the user's",
                                           name, kMarkerFile));
      }
    }
  }
  const Track track = ReadTrack((dir / "trajectory.csv").string());
  const std::vector<Event> events = ReadEvents(dir / "summary.json");
  if (track.t.back() - track.t.front() > 30.0 * 86400.0) {
    throw core::InputError({(dir / "trajectory.csv").string(), 0, 0, "time_s"},
                           "longer than the 30 days an export covers");
  }
  const std::string name = fs::absolute(dir).lexically_normal().filename().string();
  std::vector<std::string> written;
  if (opt.kml) {
    const std::string f = (dir / "trajectory.kml").string();
    config::WriteFileAtomically(f, Kml(name, track, events));
    written.push_back(f);
  }
  if (opt.czml) {
    const std::string f = (dir / "trajectory.czml").string();
    config::WriteFileAtomically(f, Czml(name, track, events));
    written.push_back(f);
  }
  return written;
}

int ExportCommand(const ExportOptions& options) {
  for (const auto& f : ExportRun(options)) fmt::print("rocket6: wrote {}\n", f);
  return 0;
}

}  // namespace rocket6::output
