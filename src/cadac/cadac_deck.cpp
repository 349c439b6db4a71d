#include "cadac/cadac_deck.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "cadac/deck_convert.hpp"
#include "config/text_file.hpp"
#include "config/yaml_reader.hpp"
#include "core/error.hpp"

namespace rocket6::cadac {
using config::CheckText;
using config::EditDistance;
using config::QuoteForMessage;
using config::ReadUserFile;
namespace {

namespace fs = std::filesystem;

constexpr std::uintmax_t kMaxDeckBytes = 16u << 20;

// One line of the deck cut into words, the comment (from "//") removed.
struct Line {
  int number = 0;
  std::vector<std::string> words;
};

std::vector<Line> Tokenize(const std::string& text) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    const auto comment = raw.find("//");
    if (comment != std::string::npos) raw.resize(comment);
    std::istringstream words(raw);
    Line line{number, {}};
    for (std::string w; words >> w;) line.words.push_back(w);
    if (!line.words.empty()) lines.push_back(std::move(line));
  }
  return lines;
}

// A value as the deck gives it: a number, or a distribution written as rocket6 YAML.
struct Value {
  double number = 0.0;
  std::string distribution;  ///< e.g. "{gauss: {mean: 0, sigma: 3}}"; empty: a plain number
  double sigma = 0.0;        ///< GAUSS sigma or MARKOV sigma (for the sensor noise keys)
  double bcor = 0.0;         ///< MARKOV: inverse correlation time, 1/s
  std::string keyword;       ///< GAUSS, UNIF, RAYL, EXP, MARKOV or empty
  int line = 0;
};

struct Assignment {
  std::string name;
  Value value;
};

struct Event {
  std::string watch, op;
  double value = 0.0;
  int line = 0;
  std::vector<Assignment> sets;
};

struct Vehicle {
  std::string label;
  int line = 0;
  std::map<std::string, Value> vars;  // the values before the first event
  std::vector<Event> events;
  std::string aero_deck, weather_deck;
  int aero_line = 0, weather_line = 0;
};

// The module variables rocket6 knows (docs/cadac_decks.md has what each becomes).
const std::set<std::string>& KnownVariables() {
  static const std::set<std::string> known = {
      // newton, kinematics
      "lonx", "latx", "alt", "dvbe", "phibdx", "thtbdx", "psibdx", "alpha0x", "beta0x",
      // environment
      "mair", "dvae", "psiwdx", "twind", "turb_length", "turb_sigma",
      // aerodynamics
      "maero", "xcg_ref", "refa", "refd", "alplimx", "alimitx",
      // propulsion
      "mprop", "vmass0", "fmass0", "fmasse", "xcg_0", "xcg_1", "moi_roll_0", "moi_roll_1",
      "moi_trans_0", "moi_trans_1", "spi", "fuel_flow_rate",
      // ins, gps, startrack
      "mins", "mgps", "almanac_time", "del_rearth", "gps_acqtime", "gps_step", "ucfreq_noise",
      "ucbias_error", "pr1_bias", "pr2_bias", "pr3_bias", "pr4_bias", "pr1_noise", "pr2_noise",
      "pr3_noise", "pr4_noise", "dr1_noise", "dr2_noise", "dr3_noise", "dr4_noise", "uctime_cor",
      "ppos", "pvel", "pclockb", "pclockf", "qpos", "qvel", "qclockb", "qclockf", "rpos", "rvel",
      "factp", "factq", "factr", "mstar", "star_el_min", "startrack_alt", "star_acqtime",
      "star_step", "az1_bias", "az2_bias", "az3_bias", "az1_noise", "az2_noise", "az3_noise",
      "el1_bias", "el2_bias", "el3_bias", "el1_noise", "el2_noise", "el3_noise",
      // guidance
      "mguide", "ltg_step", "num_stages", "dbi_desired", "dvbi_desired", "thtvdx_desired",
      "delay_ignition", "amin", "gain_ltg", "lamd_limit", "exhaust_vel1", "exhaust_vel2",
      "burnout_epoch1", "burnout_epoch2", "char_time1", "char_time2", "alphacomx", "betacomx",
      // control, tvc, rcs
      "maut", "delimx", "drlimx", "zaclp", "zacly", "factwaclp", "factwacly", "ancomx", "alcomx",
      "gainp", "gainy", "mtvc", "gtvc", "parm", "tvclimx", "dtvclimx", "zettvc", "wntvc",
      "mrcs_moment", "roll_mom_max", "pitch_mom_max", "yaw_mom_max", "dead_zone", "hysteresis",
      "rcs_tau", "thtbdcomx", "psibdcomx", "phibdcomx"};
  return known;
}

const std::set<std::string>& KnownModules() {
  static const std::set<std::string> modules = {
      "kinematics", "environment", "propulsion", "aerodynamics", "gps",      "startrack",
      "ins",        "guidance",    "control",    "rcs",          "actuator", "tvc",
      "forces",     "newton",      "euler",      "intercept"};
  return modules;
}

std::string Closest(const std::string& name, const std::set<std::string>& known) {
  std::string best;
  int best_d = 1 << 30;
  for (const auto& k : known) {
    const int d = EditDistance(name, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

// Shortest text that reads back as the same double.
std::string Num(double v) {
  if (v == 0.0) return "0";
  return fmt::format("{}", v);
}

class Parser {
 public:
  Parser(std::string file, const CadacImportOptions& opt, CadacDeck& deck)
      : file_(std::move(file)), opt_(opt), deck_(deck) {}

  [[noreturn]] void Fail(int line, const std::string& key, const std::string& msg) const {
    throw core::InputError({file_, line, 0, key}, msg);
  }
  void Warn(int line, const std::string& msg) {
    deck_.warnings.push_back(fmt::format("{}:{}: warning: {}", file_, line, msg));
  }

  double Number(const Line& l, std::size_t i, const std::string& what) const {
    if (i >= l.words.size()) Fail(l.number, what, "missing number");
    const std::string& w = l.words[i];
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(w, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != w.size() || !std::isfinite(v)) {
      Fail(l.number, what, fmt::format("expected a number, found {}", QuoteForMessage(w)));
    }
    return v;
  }

  // True when the variable is known; otherwise an error, or a warning when lenient.
  bool CheckKnown(const std::string& name, int line) {
    if (KnownVariables().count(name)) return true;
    const std::string msg = fmt::format("unknown ROCKET6 variable {} (did you mean '{}'?)",
                                        QuoteForMessage(name), Closest(name, KnownVariables()));
    if (!opt_.lenient) Fail(line, name, msg + "; --lenient makes this a warning");
    Warn(line, msg + ": ignored (--lenient)");
    return false;
  }

  void Parse(const std::vector<Line>& lines) {
    std::size_t i = 0;
    const auto at_end = [&] { return i >= lines.size(); };
    bool seen_options = false, seen_stop = false, seen_endtime = false;
    while (!at_end()) {
      const Line& l = lines[i];
      const std::string& k = l.words[0];
      if (k == "TITLE") {
        for (std::size_t j = 1; j < l.words.size(); ++j)
          deck_.title += (j > 1 ? " " : "") + l.words[j];
        ++i;
      } else if (k == "MONTE") {
        const double n = Number(l, 1, "MONTE");
        const double seed = l.words.size() > 2 ? Number(l, 2, "MONTE") : 1.0;
        if (n < 0 || n != std::floor(n) || n > static_cast<double>(sim::kMaxCampaignRuns) ||
            seed < 0 || seed != std::floor(seed) || seed > 1.8e19) {
          Fail(l.number, "MONTE",
               fmt::format("expected MONTE <runs> <seed>, whole numbers: runs from 0 to {} "
                           "(a campaign's most), seed from 0 to 1.8e19 (64 bits)",
                           sim::kMaxCampaignRuns));
        }
        deck_.monte_runs = static_cast<int64_t>(n);
        deck_.monte_seed = static_cast<uint64_t>(seed);
        monte_line_ = l.number;
        ++i;
      } else if (k == "OPTIONS") {
        seen_options = true;  // screen and file output flags: rocket6 always writes its files
        ++i;
      } else if (k == "MODULES") {
        i = ParseModules(lines, i + 1);
      } else if (k == "TIMING") {
        i = ParseTiming(lines, i + 1);
      } else if (k == "VEHICLES") {
        const double n = Number(l, 1, "VEHICLES");
        if (n < 1 || n != std::floor(n) || n > 100) {
          Fail(l.number, "VEHICLES", "expected the number of vehicles, 1 to 100");
        }
        vehicles_declared_ = static_cast<int>(n);
        vehicles_line_ = l.number;
        ++i;
      } else if (k == "HYPER6") {
        if (vehicles_declared_ == 0) Fail(l.number, "HYPER6", "HYPER6 before VEHICLES");
        i = ParseVehicle(lines, i);
      } else if (k == "ENDTIME") {
        end_time_ = Number(l, 1, "ENDTIME");
        end_line_ = l.number;
        seen_endtime = true;
        ++i;
      } else if (k == "STOP") {
        seen_stop = true;
        ++i;
        break;
      } else {
        Fail(l.number, k,
             fmt::format("unexpected {} outside a vehicle block (expected TITLE, MONTE, OPTIONS, "
                         "MODULES, TIMING, VEHICLES, HYPER6, ENDTIME or STOP)",
                         QuoteForMessage(k)));
      }
    }
    const int last = lines.empty() ? 0 : lines.back().number;
    if (!seen_options) Fail(last, "OPTIONS", "the deck has no OPTIONS line");
    if (modules_.empty()) Fail(last, "MODULES", "the deck has no MODULES block");
    if (step_s_ <= 0) Fail(last, "TIMING", "the deck has no TIMING block with int_step");
    if (!seen_endtime) Fail(last, "ENDTIME", "the deck has no ENDTIME line");
    if (!seen_stop) Fail(last, "STOP", "the deck does not end with STOP");
    if (static_cast<int>(vehicles_.size()) != vehicles_declared_) {
      Fail(vehicles_line_, "VEHICLES",
           fmt::format("VEHICLES {} but {} HYPER6 blocks", vehicles_declared_, vehicles_.size()));
    }
    CheckModules();
  }

  std::size_t ParseModules(const std::vector<Line>& lines, std::size_t i) {
    for (; i < lines.size(); ++i) {
      const Line& l = lines[i];
      if (l.words[0] == "END") return i + 1;
      const std::string& m = l.words[0];
      if (!KnownModules().count(m)) {
        Fail(l.number, m,
             fmt::format("unknown module {} (did you mean '{}'?)", QuoteForMessage(m),
                         Closest(m, KnownModules())));
      }
      std::string calls;
      for (std::size_t j = 1; j < l.words.size(); ++j) calls += l.words[j];
      if (calls.find("exec") == std::string::npos) {
        Fail(l.number, m, "rocket6 always executes this module: its line must say 'exec'");
      }
      modules_.emplace(m, l.number);
    }
    Fail(lines.empty() ? 0 : lines.back().number, "MODULES", "MODULES block without END");
  }

  // rocket6 models all sixteen of the ROCKET6 vehicle's modules; a deck without one of them
  // flies a vehicle rocket6 does not have.
  void CheckModules() {
    for (const auto& m : KnownModules()) {
      if (!modules_.count(m)) {
        Fail(modules_line(), "MODULES",
             fmt::format("module '{}' is missing: rocket6 always flies all sixteen ROCKET6 "
                         "modules (kinematics ... intercept)",
                         m));
      }
    }
  }
  int modules_line() const {
    int first = 1 << 30;
    for (const auto& [m, line] : modules_) first = std::min(first, line);
    return first - 1;
  }

  std::size_t ParseTiming(const std::vector<Line>& lines, std::size_t i) {
    for (; i < lines.size(); ++i) {
      const Line& l = lines[i];
      const std::string& k = l.words[0];
      if (k == "END") return i + 1;
      const double v = Number(l, 1, k);
      // A step or output period of zero or less would stop time (or the records) dead: refused
      // at its own line.
      if ((k == "int_step" || k == "plot_step") && !(v > 0.0)) {
        Fail(l.number, k, fmt::format("expected a period > 0 s, got {}", l.words[1]));
      }
      if (k == "int_step") {
        step_s_ = v;
        step_line_ = l.number;
      } else if (k == "plot_step") {
        plot_s_ = v;
        plot_line_ = l.number;
      } else if (k == "scrn_step" || k == "traj_step" || k == "com_step") {
        // Screen, trajectory-file and communication-bus output periods: rocket6 prints a
        // summary and records at plot_step.
      } else {
        Fail(l.number, k,
             fmt::format("unknown TIMING key {} (known: scrn_step, plot_step, traj_step, "
                         "int_step, com_step)",
                         QuoteForMessage(k)));
      }
    }
    Fail(lines.empty() ? 0 : lines.back().number, "TIMING", "TIMING block without END");
  }

  Value Stochastic(const Line& l) {
    const std::string& kw = l.words[0];
    if (l.words.size() < 2) Fail(l.number, kw, "missing variable name");
    Value v;
    v.keyword = kw == "UNI" ? "UNIF" : kw;
    v.line = l.number;
    const std::string& name = l.words[1];
    if (kw == "GAUSS") {
      const double mean = Number(l, 2, name), sigma = Number(l, 3, name);
      if (sigma < 0) Fail(l.number, name, "GAUSS sigma must be >= 0");
      v.number = mean;
      v.sigma = sigma;
      v.distribution = fmt::format("{{gauss: {{mean: {}, sigma: {}}}}}", Num(mean), Num(sigma));
    } else if (kw == "UNIF" || kw == "UNI") {
      const double a = Number(l, 2, name), b = Number(l, 3, name);
      if (a > b) Fail(l.number, name, "UNIF min must not exceed max");
      // The midpoint (the original's MONTE 0 gives (max - min)/2, MODELS.md 7.4, a bug).
      v.number = 0.5 * (a + b);
      v.distribution = fmt::format("{{uniform: {{min: {}, max: {}}}}}", Num(a), Num(b));
    } else if (kw == "RAYL") {
      const double mode = Number(l, 2, name);
      if (mode <= 0) Fail(l.number, name, "RAYL mode must be > 0");
      v.number = mode;
      v.distribution = fmt::format("{{rayleigh: {{mode: {}}}}}", Num(mode));
    } else if (kw == "EXP") {
      const double mean = Number(l, 2, name);
      if (mean <= 0) Fail(l.number, name, "EXP mean must be > 0");
      v.number = mean;
      v.distribution = fmt::format("{{exponential: {{mean: {}}}}}", Num(mean));
    } else {  // MARKOV sigma bcor
      const double sigma = Number(l, 2, name), bcor = Number(l, 3, name);
      if (sigma < 0 || bcor <= 0) {
        Fail(l.number, name, "MARKOV needs sigma >= 0 and bcor (1/correlation time) > 0");
      }
      v.number = 0.0;
      v.sigma = sigma;
      v.bcor = bcor;
    }
    return v;
  }

  std::size_t ParseVehicle(const std::vector<Line>& lines, std::size_t i) {
    Vehicle veh;
    veh.line = lines[i].number;
    for (std::size_t j = 1; j < lines[i].words.size(); ++j)
      veh.label += (j > 1 ? " " : "") + lines[i].words[j];
    ++i;
    for (; i < lines.size(); ++i) {
      const Line& l = lines[i];
      const std::string& k = l.words[0];
      if (k == "END") {
        vehicles_.push_back(std::move(veh));
        return i + 1;
      }
      if (k == "GAUSS" || k == "UNIF" || k == "UNI" || k == "RAYL" || k == "EXP" || k == "MARKOV") {
        if (!veh.events.empty()) {
          Fail(l.number, k, "stochastic values must come before the first IF (as the original)");
        }
        if (l.words.size() < 2) Fail(l.number, k, "missing variable name");
        Value v = Stochastic(l);
        if (CheckKnown(l.words[1], l.number)) veh.vars[l.words[1]] = v;
      } else if (k == "AERO_DECK" || k == "WEATHER_DECK" || k == "PROP_DECK") {
        if (l.words.size() != 2) Fail(l.number, k, "expected one file name");
        if (k == "PROP_DECK") {
          Fail(l.number, k,
               "rocket6's SLV takes its propulsion from the deck's variables; "
               "PROP_DECK tables are not supported");
        }
        (k == "AERO_DECK" ? veh.aero_deck : veh.weather_deck) = l.words[1];
        (k == "AERO_DECK" ? veh.aero_line : veh.weather_line) = l.number;
      } else if (k == "IF") {
        i = ParseEvent(lines, i, veh);
      } else if (k == "ENDIF") {
        Fail(l.number, k, "ENDIF without IF");
      } else {
        if (l.words.size() != 2) {
          Fail(l.number, k, "expected 'name value' (a variable and its number)");
        }
        Value v;
        v.number = Number(l, 1, k);
        v.line = l.number;
        if (!veh.events.empty()) {
          Fail(l.number, k, "an assignment after the first event must be inside IF ... ENDIF");
        }
        if (CheckKnown(k, l.number)) veh.vars[k] = v;
      }
    }
    Fail(veh.line, "HYPER6", "vehicle block without END");
  }

  std::size_t ParseEvent(const std::vector<Line>& lines, std::size_t i, Vehicle& veh) {
    const Line& h = lines[i];
    if (h.words.size() != 4) Fail(h.number, "IF", "expected 'IF variable op value'");
    Event ev;
    ev.watch = h.words[1];
    ev.op = h.words[2];
    ev.value = Number(h, 3, ev.watch);
    ev.line = h.number;
    if (ev.op != "<" && ev.op != ">" && ev.op != "=") {
      Fail(h.number, ev.watch,
           fmt::format("unknown operator {} (the original's are <, = and >)",
                       QuoteForMessage(ev.op)));
    }
    for (++i; i < lines.size(); ++i) {
      const Line& l = lines[i];
      const std::string& k = l.words[0];
      if (k == "ENDIF") {
        veh.events.push_back(std::move(ev));
        return i;
      }
      if (k == "IF") Fail(l.number, k, "IF inside IF (missing ENDIF?)");
      if (k == "END") Fail(l.number, k, "END inside IF (missing ENDIF?)");
      if (k == "GAUSS" || k == "UNIF" || k == "UNI" || k == "RAYL" || k == "EXP" || k == "MARKOV") {
        Fail(l.number, k,
             "stochastic values are not allowed inside IF ... ENDIF (the original "
             "mis-parses them there)");
      }
      if (l.words.size() != 2) Fail(l.number, k, "expected 'name value' inside IF ... ENDIF");
      Assignment a;
      a.name = k;
      a.value.number = Number(l, 1, k);
      a.value.line = l.number;
      if (CheckKnown(k, l.number)) ev.sets.push_back(a);
    }
    Fail(h.number, "IF", "IF without ENDIF");
  }

  const std::string file_;
  const CadacImportOptions& opt_;
  CadacDeck& deck_;
  std::map<std::string, int> modules_;
  int vehicles_declared_ = 0, vehicles_line_ = 0, monte_line_ = 0;
  double step_s_ = 0, plot_s_ = 0, end_time_ = 0;
  int step_line_ = 0, plot_line_ = 0, end_line_ = 0;
  std::vector<Vehicle> vehicles_;
};

// Writes the scenario text line by line, remembering the deck line of each.
class Writer {
 public:
  void Line(int indent, const std::string& text, int deck_line = 0, const std::string& note = "") {
    std::string s(static_cast<std::size_t>(indent), ' ');
    s += text;
    if (!note.empty()) s += "   # " + note;
    out_ += s + "\n";
    lines_.push_back(deck_line);
  }
  void Comment(int indent, const std::string& text) { Line(indent, "# " + text); }
  std::string text() const { return out_; }
  const std::vector<int>& lines() const { return lines_; }

 private:
  std::string out_;
  std::vector<int> lines_;
};

// The values of one vehicle as they stand: the block's, then each event's on top.
class State {
 public:
  State(const Parser& p, const Vehicle& v) : p_(p), v_(v), vars_(v.vars) {}

  bool Has(const std::string& n) const { return vars_.count(n) != 0; }
  const Value* Find(const std::string& n) const {
    const auto it = vars_.find(n);
    return it == vars_.end() ? nullptr : &it->second;
  }
  // A value the translation needs: the deck's, or the original's default `def` (the `def_`
  // functions).
  double Get(const std::string& n, double def) const {
    const Value* x = Find(n);
    return x ? x->number : def;
  }
  double Require(const std::string& n) const {
    const Value* x = Find(n);
    if (!x) p_.Fail(v_.line, n, fmt::format("the vehicle needs '{}'", n));
    return x->number;
  }
  int Line(const std::string& n) const {
    const Value* x = Find(n);
    return x ? x->line : 0;
  }
  int Int(const std::string& n, int def) const {
    const double v = Get(n, def);
    // A mode flag or a count: small, or it would not fit an int (found by fuzzing: 1e308).
    if (!(std::abs(v) < 1e6)) {
      p_.Fail(Line(n), n, fmt::format("expected a mode number or a count, got {}", Num(v)));
    }
    return static_cast<int>(v);  // the original truncates int variables
  }
  // The value's YAML: its distribution or its number.
  std::string Yaml(const std::string& n, double def) const {
    const Value* x = Find(n);
    if (!x) return Num(def);
    if (!x->distribution.empty() && x->keyword != "MARKOV") return x->distribution;
    return Num(x->number);
  }
  void Set(const Assignment& a) { vars_[a.name] = a.value; }

 private:
  const Parser& p_;
  const Vehicle& v_;
  std::map<std::string, Value> vars_;
};

struct StageData {
  std::string config;
  int line = 0;
  std::vector<std::pair<std::string, std::string>> keys;  // key, yaml value
  std::vector<int> lines;
  std::vector<std::string> names;  // deck variable of each key
};

}  // namespace

bool IsCadacDeck(const std::string& file) {
  if (fs::path(file).extension() == ".asc") return true;
  // Only a regular file is looked into (a FIFO would block here); anything else is left to
  // the scenario loader, which refuses it with its message. The first word is within the
  // first few kilobytes of any deck.
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  std::ifstream in(file, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  std::istringstream words(head);
  std::string first;
  words >> first;
  return first == "TITLE";
}

namespace {

class Translator {
 public:
  Translator(const Parser& p, const CadacImportOptions& opt, const CadacDeck& deck,
             const Vehicle& v, const std::string& deck_dir, std::vector<std::string>& warnings)
      : p_(p), opt_(opt), deck_(deck), v_(v), deck_dir_(deck_dir), warnings_(warnings) {}

  void Warn(int line, const std::string& msg) {
    warnings_.push_back(fmt::format("{}:{}: warning: {}", p_.file_, line, msg));
  }

  // The deck's own AERO_DECK or WEATHER_DECK, from the deck's directory: a CADAC table deck
  // (.asc, converted when the scenario loads: ReadTablesOrCadacDeck) or a rocket6 table file.
  std::string DataFile(const std::string& ref, int line, const char* keyword) {
    const fs::path path = fs::path(ref).is_absolute() ? fs::path(ref) : fs::path(deck_dir_) / ref;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      p_.Fail(line, keyword, fmt::format("{} {}: no such file: {}", keyword, ref, path.string()));
    }
    return fs::absolute(path).string();
  }

  static std::string Config(int maero, int line, const Parser& p) {
    if (maero == 13) return "slv3";
    if (maero == 12) return "slv2";
    if (maero == 11) return "slv1";
    p.Fail(line, "maero", fmt::format("maero {}: expected 13 (three stages), 12 or 11", maero));
  }

  StageData Stage(const State& s) {
    StageData d;
    d.config = Config(s.Int("maero", 13), s.Line("maero"), p_);
    const auto key = [&](const char* k, const char* var) {
      s.Require(var);
      d.keys.emplace_back(k, s.Yaml(var, 0));
      d.lines.push_back(s.Line(var));
      d.names.push_back(var);
    };
    if (s.Get("fmasse", 0.0) != 0.0) {
      p_.Fail(s.Line("fmasse"), "fmasse", "fmasse (fuel expended) must be 0 at a stage's start");
    }
    key("gross_mass_kg", "vmass0");
    key("fuel_mass_kg", "fmass0");
    key("isp_s", "spi");
    key("fuel_flow_kgps", "fuel_flow_rate");
    key("xcg_full_m", "xcg_0");
    key("xcg_empty_m", "xcg_1");
    key("roll_moi_full_kgm2", "moi_roll_0");
    key("roll_moi_empty_kgm2", "moi_roll_1");
    key("trans_moi_full_kgm2", "moi_trans_0");
    key("trans_moi_empty_kgm2", "moi_trans_1");
    key("xcg_ref_m", "xcg_ref");
    key("rcs_roll_moment_max_nm", "roll_mom_max");
    PitchYaw(s);
    key("rcs_pitch_yaw_moment_max_nm", "pitch_mom_max");
    d.line = s.Line("vmass0");
    return d;
  }

  // rocket6's RCS has one pitch-and-yaw moment (the vehicle is axisymmetric).
  void PitchYaw(const State& s) {
    if (s.Get("pitch_mom_max", 0) != s.Get("yaw_mom_max", 0)) {
      p_.Fail(s.Line("yaw_mom_max"), "yaw_mom_max",
              "rocket6's RCS has one pitch and yaw moment: pitch_mom_max and yaw_mom_max must "
              "be equal");
    }
  }

  CadacScenario Run(int index, std::size_t count) {
    State s(p_, v_);
    Writer w;
    const std::string stem = fs::path(p_.file_).stem().string();
    const std::string name = count > 1 ? fmt::format("{}_{}", stem, index + 1) : stem;
    w.Comment(0, fmt::format("Translated by 'rocket6 import-cadac' from {} (vehicle {}{}).",
                             p_.file_, index + 1, v_.label.empty() ? "" : ": " + v_.label));
    w.Comment(0,
              "The mapping of each deck variable is in docs/cadac_decks.md; '# deck N' "
              "names the deck line.");
    w.Line(0, fmt::format("name: {}", name));
    w.Line(0, fmt::format("description: \"{}\"", Escape(deck_.title)));

    // Environment: mair = |matmo|mturb|mwind| (MODELS.md 5.1).
    const int mair = s.Int("mair", 0), mair_line = s.Line("mair");
    const int matmo = mair / 100, mturb = (mair % 100) / 10, mwind = mair % 10;
    if (mair < 0 || matmo > 2 || mturb > 1 || mwind > 2) {
      p_.Fail(mair_line, "mair",
              fmt::format("mair {}: expected |matmo 0-2|mturb 0-1|mwind 0-2|", mair));
    }
    std::string weather;
    if (matmo == 2 || mwind == 2) {
      if (v_.weather_deck.empty()) {
        p_.Fail(mair_line, "mair", "matmo 2 or mwind 2 needs a WEATHER_DECK");
      }
      weather = DataFile(v_.weather_deck, v_.weather_line, "WEATHER_DECK");
    } else if (!v_.weather_deck.empty()) {
      // The original reads every table deck it names, used or not: a missing or bad one is an
      // error there too.
      const std::string unused_weather = DataFile(v_.weather_deck, v_.weather_line, "WEATHER_DECK");
      ReadTablesOrCadacDeck(unused_weather);
    }
    if (v_.aero_deck.empty()) p_.Fail(v_.line, "AERO_DECK", "the vehicle needs an AERO_DECK");
    const std::string aero = DataFile(v_.aero_deck, v_.aero_line, "AERO_DECK");

    if (opt_.rocket6_physics) {
      w.Line(0, "earth: {shape: ellipsoid, gravity: j2, rotating: true}", 0,
             "WGS84, J2 (docs/deviations.md 15: not the original's flattening typo)");
    } else {
      // The original's constants (global_constants.hpp), its flattening typo included:
      // J2 = -C20 sqrt(5) with C20 = -4.8416685e-4.
      w.Line(0,
             "earth: {shape: ellipsoid, gravity: j2, rotating: true, inverse_flattening: "
             "299.8248069684418, gm_m3ps2: 3.9860044e14, j2: 0.001082629989051944, "
             "omega_radps: 7.292115e-5}",
             0, "the original's constants, FLATTENING 3.33528106e-3 (docs/deviations.md 15)");
      w.Comment(0,
                "flown as the original flies it: the compatibility profile restores the "
                "original's ways (docs/deviations.md); for rocket6's own physics instead: "
                "rocket6 import-cadac --physics rocket6 DECK");
      w.Line(0, "compatibility: {profile: rocket6g}");
    }
    w.Line(0, "atmosphere:", mair_line);
    if (matmo == 2) {
      w.Line(2, "model: table", mair_line,
             fmt::format("deck {}: mair {}, matmo 2", mair_line, mair));
      w.Line(2, fmt::format("file: {}", Quote(weather)), v_.weather_line,
             fmt::format("deck {}: WEATHER_DECK {}", v_.weather_line, v_.weather_deck));
    } else {
      w.Line(
          2, "model: us76", mair_line,
          fmt::format("deck {}: mair {}, matmo {} (docs/deviations.md 3)", mair_line, mair, matmo));
    }
    w.Line(0, "wind:", mair_line);
    if (mwind == 2) {
      w.Line(2, "model: weather_deck", mair_line, fmt::format("mwind 2"));
      w.Line(2, fmt::format("file: {}", Quote(weather)), v_.weather_line);
      w.Line(2, fmt::format("smoothing_time_s: {}", s.Yaml("twind", 0)), s.Line("twind"), "twind");
    } else if (mwind == 1) {
      const Value* dvae = s.Find("dvae");
      if (dvae && !dvae->distribution.empty()) {
        p_.Fail(dvae->line, "dvae",
                "mwind 1 with a stochastic dvae: rocket6's constant wind is a vector, a "
                "dispersed magnitude cannot be written; give dvae a number, or disperse "
                "wind.ned_mps components");
      }
      const double speed = s.Get("dvae", 0.0);
      const double from = s.Get("psiwdx", 0.0) * M_PI / 180.0;
      // psiwdx is where the wind comes from; ned_mps is where the air moves to.
      w.Line(2, "model: constant", mair_line, "mwind 1");
      w.Line(2,
             fmt::format("ned_mps: [{}, {}, 0]", Num(Clean(-speed * std::cos(from), speed)),
                         Num(Clean(-speed * std::sin(from), speed))),
             s.Line("dvae"), "dvae from psiwdx");
      w.Line(2, fmt::format("smoothing_time_s: {}", s.Yaml("twind", 0)), s.Line("twind"), "twind");
    } else {
      w.Line(2, "model: none", mair_line, fmt::format("mwind 0"));
    }
    if (mturb == 1) {
      w.Line(0, "turbulence:", mair_line, "mturb 1: the original's Dryden gust");
      w.Line(2, "model: dryden");
      w.Line(2, fmt::format("sigma_mps: {}", s.Yaml("turb_sigma", 0)), s.Line("turb_sigma"),
             "turb_sigma");
      w.Line(2, fmt::format("length_m: {}", s.Yaml("turb_length", 0)), s.Line("turb_length"),
             "turb_length");
      w.Line(2, "period_s: 0.01");
    }

    // Values the deck gives for models its mair leaves off are not flown: say so.
    std::vector<std::string> unused;
    if (mwind != 1 && s.Has("dvae")) unused.push_back("dvae");
    if (mwind != 1 && s.Has("psiwdx")) unused.push_back("psiwdx");
    if (mwind == 0 && s.Has("twind")) unused.push_back("twind");
    if (mturb == 0 && s.Has("turb_sigma")) unused.push_back("turb_sigma");
    if (mturb == 0 && s.Has("turb_length")) unused.push_back("turb_length");
    if (matmo != 2 && mwind != 2 && !v_.weather_deck.empty()) unused.push_back("WEATHER_DECK");
    if (!unused.empty()) {
      std::string list;
      for (const auto& u : unused) list += (list.empty() ? "" : ", ") + u;
      w.Comment(0, fmt::format("deck {}: mair {} leaves these deck values unused: {}", mair_line,
                               mair, list));
    }

    // simulation
    w.Line(0, "simulation:");
    w.Line(2, fmt::format("step_s: {}", Num(p_.step_s_)), p_.step_line_, "int_step");
    // The compatibility profile: the two-step Adams-Bashforth method, one evaluation a step
    // as the original's own scheme, and second order: at the deck's step its flight is as close
    // to the original's as RK4's and Heun's (docs/cadac_decks.md). rocket6's physics keeps the
    // native scenarios' integrator.
    if (!opt_.rocket6_physics) {
      w.Line(2, "integrator: ab2", 0, "the original: modified Euler, one evaluation a step");
    }
    w.Line(2, fmt::format("record_period_s: {}", Num(p_.plot_s_ > 0 ? p_.plot_s_ : 0.1)),
           p_.plot_line_, "plot_step");
    w.Line(2, fmt::format("end_time_s: {}", Num(p_.end_time_)), p_.end_line_, "ENDTIME");
    w.Line(2, "stop_at_ground: true", 0, "module intercept");
    w.Line(2, fmt::format("seed: {}", deck_.monte_seed), p_.monte_line_, "MONTE's seed");

    // initial state
    const double dvbe = s.Require("dvbe");
    const double psi = s.Require("psibdx"), tht = s.Require("thtbdx"), phi = s.Get("phibdx", 0);
    w.Line(0, "initial:");
    w.Line(2, fmt::format("lat_deg: {}", s.Yaml("latx", s.Require("latx"))), s.Line("latx"),
           "latx");
    w.Line(2, fmt::format("lon_deg: {}", s.Yaml("lonx", s.Require("lonx"))), s.Line("lonx"),
           "lonx");
    w.Line(2, fmt::format("alt_m: {}", s.Yaml("alt", s.Require("alt"))), s.Line("alt"), "alt");
    for (const char* n : {"dvbe", "psibdx", "thtbdx", "phibdx", "alpha0x", "beta0x"}) {
      const Value* x = s.Find(n);
      if (x && !x->distribution.empty()) {
        p_.Fail(x->line, n,
                "the initial velocity is computed from dvbe, the attitude and alpha0x, beta0x: "
                "these cannot be dispersed in a deck (disperse initial.* in the scenario)");
      }
    }
    {
      // Velocity along the body's velocity vector at alpha0x, beta0x, turned into NED
      // (newton's initialisation): v_B = dvbe [cos a cos b, sin b, sin a cos b].
      const double d = M_PI / 180.0;
      const double a = s.Get("alpha0x", 0) * d, b = s.Get("beta0x", 0) * d;
      const double vb[3] = {dvbe * std::cos(a) * std::cos(b), dvbe * std::sin(b),
                            dvbe * std::sin(a) * std::cos(b)};
      const double cps = std::cos(psi * d), sps = std::sin(psi * d);
      const double cth = std::cos(tht * d), sth = std::sin(tht * d);
      const double cph = std::cos(phi * d), sph = std::sin(phi * d);
      // T_BD (3-2-1) rows; v_D = T_BD^T v_B.
      const double t[3][3] = {
          {cth * cps, cth * sps, -sth},
          {sph * sth * cps - cph * sps, sph * sth * sps + cph * cps, sph * cth},
          {cph * sth * cps + sph * sps, cph * sth * sps - sph * cps, cph * cth}};
      double vd[3];
      for (int j = 0; j < 3; ++j) {
        vd[j] = Clean(t[0][j] * vb[0] + t[1][j] * vb[1] + t[2][j] * vb[2], dvbe);
      }
      w.Line(2, fmt::format("velocity_ned_mps: [{}, {}, {}]", Num(vd[0]), Num(vd[1]), Num(vd[2])),
             s.Line("dvbe"), "dvbe along alpha0x, beta0x from the body attitude");
    }
    w.Line(2, fmt::format("psi_deg: {}", Num(psi)), s.Line("psibdx"), "psibdx");
    w.Line(2, fmt::format("theta_deg: {}", Num(tht)), s.Line("thtbdx"), "thtbdx");
    w.Line(2, fmt::format("phi_deg: {}", Num(phi)), s.Line("phibdx"), "phibdx");
    w.Line(2, "body_rates_degps: [0, 0, 0]");
    w.Line(2, "body_rates_frame: earth");

    // The stages: the block's values, then each event that loads new stage data.
    std::vector<StageData> stages;
    stages.push_back(Stage(s));
    {
      State t = s;
      for (const Event& ev : v_.events) {
        bool loads = false;
        for (const auto& a : ev.sets) {
          t.Set(a);
          loads = loads || a.name == "vmass0";
        }
        if (loads) stages.push_back(Stage(t));
      }
    }
    w.Line(0, "vehicle:");
    w.Line(2, "model: slv");
    w.Line(2, fmt::format("aero_deck: {}", Quote(aero)), v_.aero_line,
           fmt::format("deck {}: AERO_DECK {}", v_.aero_line, v_.aero_deck));
    w.Line(2, fmt::format("ref_area_m2: {}", s.Yaml("refa", s.Require("refa"))), s.Line("refa"),
           "refa");
    w.Line(2, fmt::format("ref_length_m: {}", s.Yaml("refd", s.Require("refd"))), s.Line("refd"),
           "refd");
    w.Line(2, fmt::format("nozzle_station_m: {}", s.Yaml("parm", s.Require("parm"))),
           s.Line("parm"), "parm");
    w.Line(2, fmt::format("alpha_limit_deg: {}", s.Yaml("alplimx", 20)), s.Line("alplimx"),
           "alplimx");
    w.Line(2, fmt::format("load_limit_g: {}", s.Yaml("alimitx", 5)), s.Line("alimitx"), "alimitx");
    w.Line(2, "tvc:", s.Line("mtvc"), "second-order nozzle (mtvc 2)");
    w.Line(4, fmt::format("natural_frequency_radps: {}", s.Yaml("wntvc", 100)), s.Line("wntvc"),
           "wntvc");
    w.Line(4, fmt::format("damping: {}", s.Yaml("zettvc", 0.7)), s.Line("zettvc"), "zettvc");
    w.Line(4, fmt::format("limit_deg: {}", s.Yaml("tvclimx", 10)), s.Line("tvclimx"), "tvclimx");
    w.Line(4, fmt::format("rate_limit_degps: {}", s.Yaml("dtvclimx", 200)), s.Line("dtvclimx"),
           "dtvclimx");
    w.Line(4, fmt::format("gain: {}", s.Yaml("gtvc", 1)), s.Line("gtvc"), "gtvc");
    w.Line(2, "stages:");
    for (std::size_t k = 0; k < stages.size(); ++k) {
      const StageData& d = stages[k];
      w.Line(4, fmt::format("- aero_config: {}", d.config), d.line,
             fmt::format("stage {}: maero {}", k + 1, d.config));
      for (std::size_t j = 0; j < d.keys.size(); ++j) {
        w.Line(6, fmt::format("{}: {}", d.keys[j].first, d.keys[j].second), d.lines[j],
               fmt::format("deck {}: {}", d.lines[j], d.names[j]));
      }
    }

    // control: no period_s, which then follows simulation.step_s (int_step) as the original's
    // modules do, and follows --step too.
    w.Line(0, "control:");
    w.Line(2, "autopilot:");
    w.Line(4, fmt::format("zeta_pitch: {}", s.Yaml("zaclp", 1)), s.Line("zaclp"), "zaclp");
    w.Line(4, fmt::format("zeta_yaw: {}", s.Yaml("zacly", 1)), s.Line("zacly"), "zacly");
    w.Line(4, fmt::format("freq_factor_pitch: {}", s.Yaml("factwaclp", 0.5)), s.Line("factwaclp"),
           "factwaclp");
    w.Line(4, fmt::format("freq_factor_yaw: {}", s.Yaml("factwacly", 0.5)), s.Line("factwacly"),
           "factwacly");
    if (s.Has("gainp")) {
      w.Line(4, fmt::format("gain_pitch: {}", s.Yaml("gainp", 0)), s.Line("gainp"), "gainp");
    }
    if (s.Has("gainy")) {
      w.Line(4, fmt::format("gain_yaw: {}", s.Yaml("gainy", 0)), s.Line("gainy"), "gainy");
    }
    if (s.Get("delimx", 10) != s.Get("drlimx", 10)) {
      p_.Fail(s.Line("drlimx"), "drlimx",
              "rocket6 has one nozzle command limit: delimx and drlimx must be equal");
    }
    w.Line(4, fmt::format("delta_limit_deg: {}", s.Yaml("delimx", 10)), s.Line("delimx"),
           "delimx, drlimx");
    w.Line(2, "rcs:");
    w.Line(4, fmt::format("dead_zone_deg: {}", s.Yaml("dead_zone", 0.4)), s.Line("dead_zone"),
           "dead_zone");
    w.Line(4, fmt::format("hysteresis_deg: {}", s.Yaml("hysteresis", 0.1)), s.Line("hysteresis"),
           "hysteresis");
    w.Line(4, fmt::format("lead_time_s: {}", s.Yaml("rcs_tau", 1)), s.Line("rcs_tau"), "rcs_tau");

    // flight mode at lift-off
    Modes m0 = ModesOf(s);
    w.Line(0, "flight:");
    const int mprop = s.Int("mprop", 0);
    if (mprop == 3 || mprop == 4) {
      w.Line(2, "ignite_stage: 1", s.Line("mprop"), fmt::format("mprop {}", mprop));
    } else if (mprop != 0) {
      p_.Fail(s.Line("mprop"), "mprop", fmt::format("mprop {}: expected 0, 3 or 4", mprop));
    }
    const std::string c0 = Control(m0, s.Line("mrcs_moment"), false);
    w.Line(2, fmt::format("control: {}", c0), s.Line("mrcs_moment"),
           fmt::format("maut {}, mtvc {}, mrcs_moment {}", m0.maut, m0.mtvc, m0.mrcs));
    if (c0 == "rcs_attitude") {
      w.Line(2,
             fmt::format("attitude_cmd_deg: [{}, {}, {}]", Num(s.Get("psibdcomx", 0)),
                         Num(s.Get("thtbdcomx", 0)), Num(s.Get("phibdcomx", 0))),
             s.Line("thtbdcomx"), "psibdcomx, thtbdcomx, phibdcomx");
    }
    if (c0 == "tvc_acceleration") {
      w.Line(2, fmt::format("normal_accel_cmd_g: {}", Num(s.Get("ancomx", 0))), s.Line("ancomx"),
             "ancomx");
      w.Line(2, fmt::format("lateral_accel_cmd_g: {}", Num(s.Get("alcomx", 0))), s.Line("alcomx"),
             "alcomx");
    }

    // guidance, when an event engages LTG (mguide 5)
    bool guided = s.Int("mguide", 0) == 5;
    for (const Event& ev : v_.events)
      for (const auto& a : ev.sets) guided = guided || (a.name == "mguide" && a.value.number == 5);
    if (s.Int("mguide", 0) == 5) {
      p_.Fail(s.Line("mguide"), "mguide",
              "mguide 5 at lift-off: rocket6's LTG is engaged by an event (stage 2 ignition)");
    }
    if (guided) WriteGuidance(w, s);
    WriteNavigation(w, s);
    WriteSequence(w, s, guided);

    CadacScenario out;
    out.yaml = w.text();
    out.deck_lines = w.lines();
    out.name = name;
    return out;
  }

  struct Modes {
    int maut = 0, mtvc = 0, mrcs = 0, mguide = 0;
  };
  static Modes ModesOf(const State& s) {
    return {s.Int("maut", 0), s.Int("mtvc", 0), s.Int("mrcs_moment", 0), s.Int("mguide", 0)};
  }

  // rocket6's flight control for the original's mode numbers (maut = |mauty|mautp|, mtvc,
  // mrcs_moment = |rcs_type|rcs_mode|; MODELS.md 10.13-10.15).
  std::string Control(const Modes& m, int line, bool in_event) {
    const int rcs_mode = m.mrcs % 10;
    if (m.mrcs != 0 && m.mrcs / 10 != 2) {
      p_.Fail(line, "mrcs_moment",
              fmt::format("mrcs_moment {}: rocket6 flies the on/off thrusters, rcs_type 2 "
                          "(mrcs_moment 20-23)",
                          m.mrcs));
    }
    if (m.maut != 0) {
      if (m.maut != 53 || m.mtvc != 2 || rcs_mode != 0) {
        p_.Fail(line, "maut",
                fmt::format("maut {}, mtvc {}, mrcs_moment {}: rocket6's autopilot mode is maut "
                            "53 (acceleration autopilots) with mtvc 2 and mrcs_moment 20 (RCS "
                            "roll hold)",
                            m.maut, m.mtvc, m.mrcs));
      }
      return "tvc_acceleration";
    }
    if (m.mtvc != 0) {
      p_.Fail(line, "mtvc", fmt::format("mtvc {} without an autopilot (maut 0)", m.mtvc));
    }
    if (m.mrcs == 0) return "none";
    if (rcs_mode == 1) return "rcs_attitude";
    if (rcs_mode == 2) {
      if (m.mguide != 5) {
        p_.Fail(line, "mrcs_moment", "mrcs_moment 22 (thrust direction) needs mguide 5 (LTG)");
      }
      return "rcs_thrust_direction";
    }
    if (rcs_mode == 3) {
      if (!in_event) {
        p_.Fail(line, "mrcs_moment", "mrcs_moment 23 (incidence hold) is not modelled");
      }
      // rocket6 has no alpha/beta hold: after cut-off, out of the atmosphere, the attitude
      // does not change the trajectory, so the vehicle holds the attitude it has.
      Warn(line,
           "mrcs_moment 23 (RCS holds alphacomx, betacomx) is not modelled by rocket6: the "
           "vehicle holds its attitude instead (rcs_attitude, hold_attitude)");
      return "rcs_attitude_incidence";
    }
    p_.Fail(line, "mrcs_moment", fmt::format("mrcs_moment {}: expected 20 to 23", m.mrcs));
  }

  void WriteGuidance(Writer& w, const State& s) {
    const int n = s.Int("num_stages", 2);
    if (n != 2) {
      p_.Fail(s.Line("num_stages"), "num_stages",
              fmt::format("num_stages {}: the deck's LTG variables describe two stages", n));
    }
    w.Line(0, "guidance:", s.Line("mguide"), "mguide 5: linear tangent guidance");
    w.Line(2, fmt::format("period_s: {}", s.Yaml("ltg_step", s.Require("ltg_step"))),
           s.Line("ltg_step"), "ltg_step");
    w.Line(2, "target:");
    w.Line(4, fmt::format("radius_m: {}", s.Yaml("dbi_desired", s.Require("dbi_desired"))),
           s.Line("dbi_desired"), "dbi_desired");
    w.Line(4,
           fmt::format("inertial_speed_mps: {}", s.Yaml("dvbi_desired", s.Require("dvbi_desired"))),
           s.Line("dvbi_desired"), "dvbi_desired");
    w.Line(4,
           fmt::format("flight_path_angle_deg: {}",
                       s.Yaml("thtvdx_desired", s.Require("thtvdx_desired"))),
           s.Line("thtvdx_desired"),
           "thtvdx_desired, here of the inertial velocity (docs/deviations.md 19)");
    w.Line(2, "stages:");
    for (int k = 1; k <= 2; ++k) {
      const std::string ev = fmt::format("exhaust_vel{}", k), ct = fmt::format("char_time{}", k),
                        be = fmt::format("burnout_epoch{}", k);
      w.Line(4,
             fmt::format("- {{exhaust_velocity_mps: {}, characteristic_time_s: {}, "
                         "burnout_epoch_s: {}}}",
                         s.Yaml(ev, s.Require(ev)), s.Yaml(ct, s.Require(ct)),
                         s.Yaml(be, s.Require(be))),
             s.Line(ev), fmt::format("{}, {}, {}", ev, ct, be));
    }
    w.Line(2, fmt::format("ignition_delay_s: {}", s.Yaml("delay_ignition", 0.1)),
           s.Line("delay_ignition"), "delay_ignition");
    w.Line(2, fmt::format("min_accel_mps2: {}", s.Yaml("amin", 3)), s.Line("amin"), "amin");
    std::string turn_rate_limit = s.Yaml("lamd_limit", 0.01);
    if (opt_.rocket6_physics && s.Get("lamd_limit", 0.01) == 0.01) {
      // docs/deviations.md 39: the native scenarios' limit.
      w.Comment(2,
                "the deck's lamd_limit 0.01 rad/s is REPLACED by 0.03, as in scenarios/"
                "slv_insertion*.yaml: 0.01 saturates on feasible targets (docs/deviations.md 39)");
      turn_rate_limit = "0.03";
    }
    w.Line(2, fmt::format("turn_rate_limit_radps: {}", turn_rate_limit), s.Line("lamd_limit"),
           "lamd_limit");
    if (opt_.rocket6_physics) {
      // docs/deviations.md 34: not in the original; the native scenarios' values.
      w.Comment(2,
                "rocket6 ADDS the attitude control's cone about the air-relative velocity "
                "(docs/deviations.md 34)");
      w.Line(2,
             "aero_steering_limit: {qbar_alpha_max_kpa_deg: 150, alpha_max_deg: 18, "
             "qbar_high_pa: 1000, alpha_max_low_deg: 27, release_qbar_pa: 100}");
    }
    if (s.Has("gain_ltg")) {
      w.Comment(2, fmt::format("deck {}: gain_ltg is not used: rocket6's LTG turns the vehicle "
                               "with RCS, not through acceleration commands",
                               s.Line("gain_ltg")));
    }
  }

  // All four channels (three stars) of a sensor error must be alike: rocket6 has one
  // sigma per kind.
  const Value* Channels(const State& s, const std::vector<std::string>& names,
                        const char* keyword) {
    const Value* first = nullptr;
    for (const auto& n : names) {
      const Value* x = s.Find(n);
      if (!x) continue;
      if (x->keyword != keyword) {
        p_.Fail(x->line, n,
                fmt::format("expected {} {} (mean 0) for this sensor error", keyword, n));
      }
      if (x->keyword == std::string("GAUSS") && x->number != 0.0) {
        p_.Fail(x->line, n, "a sensor bias is drawn with mean 0: GAUSS name 0 sigma");
      }
      if (first && (x->sigma != first->sigma || x->bcor != first->bcor)) {
        p_.Fail(x->line, n,
                fmt::format("rocket6 has one sigma for all channels: {} differs from {}", n,
                            names.front()));
      }
      if (!first) first = x;
    }
    return first;
  }

  void WriteNavigation(Writer& w, const State& s) {
    const int mins = s.Int("mins", 0), mgps = s.Int("mgps", 0), mstar = s.Int("mstar", 0);
    if (mins > 1 || mgps > 1 || mstar > 1 || mins < 0 || mgps < 0 || mstar < 0) {
      p_.Fail(s.Line(mins > 1   ? "mins"
                     : mgps > 1 ? "mgps"
                                : "mstar"),
              "mins", "mins, mgps and mstar start at 0 (off) or 1 (on)");
    }
    if (mins == 0 && mgps == 0 && mstar == 0) return;
    w.Line(0, "navigation:");
    w.Line(2, "ins:");
    w.Line(4, fmt::format("mode: {}", mins == 1 ? "errors" : "ideal"), s.Line("mins"),
           fmt::format("mins {}", mins));
    if (mins == 1) {
      w.Comment(4, "the original's instrument errors (def_ins, MODELS.md 10.9), not deck values");
      w.Line(4,
             "gyro: {misalignment_rad: [1.1e-4, 1.1e-4, 1.1e-4], scale_factor: [2.0e-5, "
             "2.0e-5, 2.0e-5], bias_radps: [1.0e-6, 1.0e-6, 1.0e-6]}");
      w.Line(4,
             "accel: {misalignment_rad: [1.1e-4, 1.1e-4, 1.1e-4], scale_factor: [5.0e-4, "
             "5.0e-4, 5.0e-4], bias_mps2: [3.56e-3, 3.56e-3, 3.56e-3]}");
      w.Line(4,
             "initial_sigma: {position_m: [4.550, 4.549, 10.683], velocity_mps: [0.0437, "
             "0.0415, 0.0548], tilt_rad: [2.33e-4, 2.30e-4, 3.59e-4]}");
    }
    if (mgps == 1) {
      w.Line(2, "gps:");
      w.Line(4, "enabled: true", s.Line("mgps"), "mgps 1");
      const auto num = [&](const char* key, const char* var, double def) {
        w.Line(4, fmt::format("{}: {}", key, s.Yaml(var, def)), s.Line(var), var);
      };
      num("almanac_time_s", "almanac_time", 80000);
      num("clear_altitude_m", "del_rearth", 2317000);
      num("acquisition_time_s", "gps_acqtime", 10);
      num("update_period_s", "gps_step", 1);
      if (const Value* x = Channels(s, {"ucbias_error"}, "GAUSS")) {
        w.Line(4, fmt::format("clock_bias_sigma_m: {}", Num(x->sigma)), x->line,
               "GAUSS ucbias_error");
      }
      const auto markov = [&](const std::vector<std::string>& names, const char* sigma_key,
                              const char* tau_key) {
        if (const Value* x = Channels(s, names, "MARKOV")) {
          w.Line(4, fmt::format("{}: {}", sigma_key, Num(x->sigma)), x->line,
                 fmt::format("MARKOV {} sigma", names.front()));
          w.Line(4, fmt::format("{}: {}", tau_key, Num(1.0 / x->bcor)), x->line,
                 fmt::format("1 / bcor {}", Num(x->bcor)));
        }
      };
      markov({"ucfreq_noise"}, "clock_freq_sigma_mps", "clock_freq_tau_s");
      if (const Value* x = Channels(s, {"pr1_bias", "pr2_bias", "pr3_bias", "pr4_bias"}, "GAUSS")) {
        w.Line(4, fmt::format("pseudorange_bias_sigma_m: {}", Num(x->sigma)), x->line,
               "GAUSS pr1..4_bias");
      }
      markov({"pr1_noise", "pr2_noise", "pr3_noise", "pr4_noise"}, "pseudorange_noise_sigma_m",
             "pseudorange_noise_tau_s");
      markov({"dr1_noise", "dr2_noise", "dr3_noise", "dr4_noise"}, "range_rate_noise_sigma_mps",
             "range_rate_noise_tau_s");
      w.Line(4, "filter:");
      const auto f = [&](const char* key, const char* var, double def) {
        w.Line(6, fmt::format("{}: {}", key, s.Yaml(var, def)), s.Line(var), var);
      };
      f("p_position_m", "ppos", 5);
      f("p_velocity_mps", "pvel", 0.2);
      f("p_clock_bias_m", "pclockb", 3);
      f("p_clock_freq_mps", "pclockf", 1);
      f("q_position_m", "qpos", 0.1);
      f("q_velocity_mps", "qvel", 0.01);
      f("q_clock_bias_m", "qclockb", 0.5);
      f("q_clock_freq_mps", "qclockf", 0.1);
      f("r_pseudorange_m", "rpos", 1);
      f("r_range_rate_mps", "rvel", 0.1);
      f("clock_corr_time_s", "uctime_cor", 100);
      f("factor_p", "factp", 0);
      f("factor_q", "factq", 0);
      f("factor_r", "factr", 0);
    }
    if (mstar == 1) {
      w.Line(2, "star_tracker:");
      w.Line(4, "enabled: true", s.Line("mstar"), "mstar 1");
      const auto num = [&](const char* key, const char* var, double def) {
        w.Line(4, fmt::format("{}: {}", key, s.Yaml(var, def)), s.Line(var), var);
      };
      num("min_altitude_m", "startrack_alt", 30000);
      num("acquisition_time_s", "star_acqtime", 20);
      num("update_period_s", "star_step", 10);
      num("min_elevation_deg", "star_el_min", 1);
      if (const Value* x =
              Channels(s, {"az1_bias", "az2_bias", "az3_bias", "el1_bias", "el2_bias", "el3_bias"},
                       "GAUSS")) {
        w.Line(4, fmt::format("bias_sigma_rad: {}", Num(x->sigma)), x->line,
               "GAUSS az1..3_bias, el1..3_bias");
      }
      if (const Value* x = Channels(
              s, {"az1_noise", "az2_noise", "az3_noise", "el1_noise", "el2_noise", "el3_noise"},
              "MARKOV")) {
        w.Line(4, fmt::format("noise_sigma_rad: {}", Num(x->sigma)), x->line,
               "MARKOV az1..3_noise, el1..3_noise");
        w.Line(4, fmt::format("noise_tau_s: {}", Num(1.0 / x->bcor)), x->line,
               fmt::format("1 / bcor {}", Num(x->bcor)));
      }
    }
  }

  void WriteSequence(Writer& w, const State& s0, bool guided) {
    if (v_.events.empty()) return;
    w.Line(0, "sequence:");
    State s = s0;
    Modes before = ModesOf(s);
    int stage = 1;
    for (std::size_t k = 0; k < v_.events.size(); ++k) {
      const Event& ev = v_.events[k];
      std::set<std::string> set_here;
      bool loads = false;
      for (const auto& a : ev.sets) {
        s.Set(a);
        set_here.insert(a.name);
        loads = loads || a.name == "vmass0";
      }
      const Modes m = ModesOf(s);

      // The condition (docs/deviations.md 18: it holds at the first step boundary where the
      // value is reached, where the original tests the previous step with a strict >).
      std::string when, name;
      if (ev.watch == "time" && ev.op == ">") {
        when = fmt::format("{{time_s: {}}}", Num(ev.value));
      } else if (ev.watch == "event_time" && ev.op == ">") {
        when = fmt::format("{{after_previous_s: {}}}", Num(ev.value));
      } else if (ev.watch == "thrust" && ev.op == "=" && ev.value == 0) {
        when = "{burnout: true}";
      } else if (ev.watch == "beco_flag" && ev.op == "=" && ev.value == 1) {
        when = "{beco: true}";
      } else {
        p_.Fail(ev.line, ev.watch,
                fmt::format("IF {} {} {}: rocket6's events are 'time > t', 'event_time > t', "
                            "'thrust = 0' (burn-out) and 'beco_flag = 1' (cut-off)",
                            ev.watch, ev.op, Num(ev.value)));
      }
      std::vector<std::string> set;
      std::vector<std::string> notes;
      if (loads) {
        ++stage;
        set.push_back(fmt::format("ignite_stage: {}", stage));
        name = fmt::format("stage{}_ignition", stage);
      }
      // At cut-off, mguide 0 ends the guidance, which BECO does in rocket6 anyway: the
      // steering keeps its last direction unless the control modes change too.
      const bool at_beco = when == "{beco: true}";
      Modes steer = m;
      if (at_beco && m.mguide == 0 && before.mguide == 5) steer.mguide = 5;
      const bool modes_changed = set_here.count("maut") || set_here.count("mtvc") ||
                                 set_here.count("mrcs_moment") ||
                                 (set_here.count("mguide") && steer.mguide != before.mguide);
      std::string control;
      if (modes_changed) {
        control = Control(steer, ev.line, true);
        if (control == "rcs_attitude_incidence") {
          set.push_back("control: rcs_attitude");
          set.push_back("hold_attitude: true");
          notes.push_back(
              "mrcs_moment 23 (alpha/beta hold) is not modelled: the attitude at "
              "this event is held instead (see the warning)");
        } else if (control != "none" || m.mrcs != before.mrcs || m.maut != before.maut) {
          set.push_back("control: " + control);
          if (control == "rcs_thrust_direction") set.push_back("hold_attitude: true");
          if (control == "rcs_attitude") {
            if (set_here.count("thtbdcomx") || set_here.count("psibdcomx") ||
                set_here.count("phibdcomx")) {
              set.push_back(fmt::format("attitude_cmd_deg: [{}, {}, {}]",
                                        Num(s.Get("psibdcomx", 0)), Num(s.Get("thtbdcomx", 0)),
                                        Num(s.Get("phibdcomx", 0))));
            } else {
              set.push_back("hold_attitude: true");
            }
          }
        }
        if (m.mguide == 5 && before.mguide != 5) set.push_back("start_guidance: true");
        if (m.mguide == 0 && before.mguide == 5 && when != "{beco: true}") {
          p_.Fail(ev.line, "mguide", "mguide 0 before cut-off: rocket6's LTG runs to BECO");
        }
      }
      if (set_here.count("mprop")) {
        const int mprop = s.Int("mprop", 0);
        if (mprop == 0 && when != "{beco: true}") {
          p_.Fail(ev.line, "mprop",
                  "mprop 0 (motor off) is only possible at cut-off "
                  "(IF beco_flag = 1)");
        }
        if ((mprop == 3 || mprop == 4) && !loads) {
          p_.Fail(ev.line, "mprop", "mprop 3 or 4 in an event must load a stage (vmass0 ...)");
        }
      }
      if (control == "tvc_acceleration" || set_here.count("ancomx")) {
        double ancomx = s.Get("ancomx", 0);
        if (ancomx == -0.15 && guided && opt_.rocket6_physics) {
          // docs/deviations.md 24: with the deck's -0.15 g rocket6's SLV climbs too steeply
          // and reaches no cut-off; the native scenarios fly -0.38 g.
          notes.push_back(
              "the deck's ancomx -0.15 g is REPLACED by -0.38 g, as in scenarios/"
              "slv_insertion*.yaml: with -0.15 g rocket6's SLV climbs too steeply and reaches "
              "no cut-off (docs/deviations.md 24)");
          Warn(s.Line("ancomx"), "ancomx -0.15 replaced by -0.38 (docs/deviations.md 24)");
          ancomx = -0.38;
        }
        set.push_back(fmt::format("normal_accel_cmd_g: {}", Num(ancomx)));
        if (set_here.count("alcomx")) {
          set.push_back(fmt::format("lateral_accel_cmd_g: {}", Num(s.Get("alcomx", 0))));
        }
      }
      // RCS moments set without a new stage override the stage's.
      if (!loads && (set_here.count("roll_mom_max") || set_here.count("pitch_mom_max") ||
                     set_here.count("yaw_mom_max"))) {
        PitchYaw(s);
        set.push_back(fmt::format("rcs_roll_moment_max_nm: {}", Num(s.Get("roll_mom_max", 0))));
        set.push_back(
            fmt::format("rcs_pitch_yaw_moment_max_nm: {}", Num(s.Get("pitch_mom_max", 0))));
      }
      if (set_here.count("dead_zone")) {
        set.push_back(fmt::format("rcs_dead_zone_deg: {}", Num(s.Get("dead_zone", 0.4))));
      }
      if (set_here.count("hysteresis")) {
        set.push_back(fmt::format("rcs_hysteresis_deg: {}", Num(s.Get("hysteresis", 0.1))));
      }
      if (set_here.count("rcs_tau")) {
        set.push_back(fmt::format("rcs_lead_time_s: {}", Num(s.Get("rcs_tau", 1))));
      }
      if (opt_.rocket6_physics && control == "rcs_thrust_direction" &&
          !set_here.count("dead_zone") && !set_here.count("hysteresis") &&
          s.Get("dead_zone", 0.4) == 0.4 && s.Get("hysteresis", 0.1) == 0.1) {
        // docs/deviations.md 23: a 0.4 deg pointing band is a 0.4 deg thrust-direction error
        // at cut-off; the native scenarios narrow it for the guided upper stages.
        notes.push_back(
            "the deck's RCS dead zone 0.4 deg and hysteresis 0.1 deg are REPLACED by 0.05 and "
            "0.02 deg for the guided upper stages, as in scenarios/slv_insertion*.yaml: a 0.4 "
            "deg pointing band is a 0.4 deg thrust-direction error at cut-off "
            "(docs/deviations.md 23)");
        Warn(ev.line,
             "upper-stage RCS dead zone 0.4/0.1 deg replaced by 0.05/0.02 deg "
             "(docs/deviations.md 23)");
        set.push_back("rcs_dead_zone_deg: 0.05");
        set.push_back("rcs_hysteresis_deg: 0.02");
      }
      for (const char* ignored : {"alphacomx", "betacomx"}) {
        if (set_here.count(ignored) && control != "rcs_attitude_incidence") {
          p_.Fail(ev.line, ignored, fmt::format("{} is used only with mrcs_moment 23", ignored));
        }
      }
      for (const auto& n : set_here) {
        static const std::set<std::string> handled = {
            "maut",         "mtvc",          "mrcs_moment", "mguide",    "mprop",
            "ancomx",       "alcomx",        "maero",       "xcg_ref",   "vmass0",
            "fmass0",       "fmasse",        "xcg_0",       "xcg_1",     "moi_roll_0",
            "moi_roll_1",   "moi_trans_0",   "moi_trans_1", "spi",       "fuel_flow_rate",
            "roll_mom_max", "pitch_mom_max", "yaw_mom_max", "dead_zone", "hysteresis",
            "rcs_tau",      "thtbdcomx",     "psibdcomx",   "phibdcomx", "alphacomx",
            "betacomx"};
        if (!handled.count(n)) {
          p_.Fail(
              ev.line, n,
              fmt::format("{} cannot change in flight in rocket6 (set it before the first IF)", n));
        }
        if (!loads && (n == "maero" || n == "xcg_ref" || n == "vmass0" || n == "fmass0" ||
                       n == "spi" || n == "fuel_flow_rate" || n == "xcg_0" || n == "xcg_1")) {
          p_.Fail(ev.line, n, fmt::format("{} changes only with a new stage (vmass0 ...)", n));
        }
      }
      if (opt_.rocket6_physics && guided && stage == 1 && when == "{burnout: true}" &&
          set.empty()) {
        // docs/deviations.md 34: the statically unstable vehicle is held by the RCS through
        // the coast to stage-2 ignition, as in scenarios/slv_insertion*.yaml.
        notes.push_back(
            "rocket6 ADDS: the RCS holds the attitude through the coast (docs/deviations.md 34)");
        set.push_back("control: rcs_attitude");
        set.push_back("hold_attitude: true");
      }
      if (name.empty()) {
        if (when == "{time_s: " + Num(ev.value) + "}" && control == "tvc_acceleration") {
          name = "pitch_program";
        } else if (when == "{burnout: true}") {
          name = fmt::format("stage{}_burnout", stage);
        } else if (when == "{beco: true}") {
          name = "insertion";
        } else {
          name = fmt::format("event{}", k + 1);
        }
      }
      w.Comment(2, fmt::format("deck {}: IF {} {} {}", ev.line, ev.watch, ev.op, Num(ev.value)));
      for (const auto& n : notes) w.Comment(2, n);
      w.Line(2, fmt::format("- name: {}", name), ev.line);
      w.Line(4, fmt::format("when: {}", when), ev.line);
      if (!set.empty()) {
        std::string text = "set: {";
        for (std::size_t j = 0; j < set.size(); ++j) text += (j ? ", " : "") + set[j];
        w.Line(4, text + "}", ev.line);
      }
      before = m;
    }
  }

  static double Clean(double x, double scale) {
    return std::abs(x) < 1e-12 * std::max(1.0, std::abs(scale)) ? 0.0 : x;
  }
  static std::string Escape(const std::string& t) {
    std::string o;
    for (char c : t) {
      if (c == '"' || c == '\\') o += '\\';
      o += c;
    }
    return o;
  }
  static std::string Quote(const std::string& path) {
    std::string q(1, '"');
    q.append(Escape(path));
    q.push_back('"');
    return q;
  }

  const Parser& p_;
  const CadacImportOptions& opt_;
  const CadacDeck& deck_;
  const Vehicle& v_;
  std::string deck_dir_;
  std::vector<std::string>& warnings_;
};

}  // namespace

CadacDeck ImportCadacDeck(const std::string& file, const CadacImportOptions& options) {
  const std::string text = ReadUserFile(file, "CADAC input deck", kMaxDeckBytes);
  CheckText(text, file);
  CadacDeck deck;
  deck.file = file;
  Parser parser(file, options, deck);
  parser.Parse(Tokenize(text));
  const std::string dir = fs::path(file).parent_path().string();
  for (std::size_t k = 0; k < parser.vehicles_.size(); ++k) {
    Translator t(parser, options, deck, parser.vehicles_[k], dir.empty() ? "." : dir,
                 deck.warnings);
    deck.vehicles.push_back(t.Run(static_cast<int>(k), parser.vehicles_.size()));
  }
  return deck;
}

namespace {

// What names a vehicle's translation in messages.
std::string TranslationName(const CadacDeck& deck, const CadacScenario& sc) {
  return fmt::format("{}.yaml (the translation of {})", sc.name, deck.file);
}

// Runs `load`, reporting a problem of the translation at the deck line its value came from.
template <typename Load>
auto AtDeckLines(const CadacDeck& deck, std::size_t vehicle, Load load) {
  const CadacScenario& sc = deck.vehicles.at(vehicle);
  try {
    return load(sc);
  } catch (const core::InputError& e) {
    const core::InputLocation& w = e.where();
    if (w.file != TranslationName(deck, sc)) throw;
    const int yaml_line = w.line;
    const int deck_line = yaml_line >= 1 && yaml_line <= static_cast<int>(sc.deck_lines.size())
                              ? sc.deck_lines[static_cast<std::size_t>(yaml_line - 1)]
                              : 0;
    throw core::InputError(
        {deck.file, deck_line, 0, w.key},
        fmt::format("{} (in its translation, scenario line {})", e.message(), yaml_line));
  }
}

}  // namespace

scenario::ScenarioTemplate LoadCadacTemplate(const CadacDeck& deck, std::size_t vehicle,
                                             const std::vector<std::string>& overrides) {
  return AtDeckLines(deck, vehicle, [&](const CadacScenario& sc) {
    // The translation names its data files by absolute paths; the deck's directory resolves
    // any other.
    const std::string dir = fs::path(deck.file).parent_path().string();
    return scenario::ScenarioTemplate::FromText(sc.yaml, TranslationName(deck, sc), dir, overrides,
                                                {.tables = ReadTablesOrCadacDeck, .data_dir = {}});
  });
}

scenario::LoadedScenario LoadCadacScenario(const CadacDeck& deck, std::size_t vehicle,
                                           const std::vector<std::string>& overrides,
                                           const scenario::LoadOptions& options) {
  const scenario::ScenarioTemplate t = LoadCadacTemplate(deck, vehicle, overrides);
  return AtDeckLines(deck, vehicle,
                     [&](const CadacScenario&) { return t.Sample(options.run_seed); });
}

}  // namespace rocket6::cadac
