// The output-place rule for single files and run directories (issue 28): the calendar of
// initial.epoch_utc, a pre-marker run directory's names, an input under --overwrite, the
// current directory, a marker that is a FIFO, the figure file matplotlib writes, and the
// trajectory size warning.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <future>
#include <string>

#include "core/error.hpp"
#include "input_error_of.hpp"
#include "output/output_place.hpp"
#include "output/plot.hpp"
#include "runner/runner.hpp"
#include "scenario/scenario_loader.hpp"
#include "scratch_dir.hpp"

namespace rocket6 {
namespace {

namespace fs = std::filesystem;
using testing_support::ScratchDir;

using testing_support::InputErrorOf;

// The Gregorian calendar: leap years every 4, not every 100, again every 400 (2000 is one,
// 1900 and 2100 are not).
TEST(ParseUtc, DaysOfTheMonthByTheGregorianCalendar) {
  EXPECT_TRUE(scenario::ParseUtc("2024-02-29T00:00:00Z"));
  EXPECT_TRUE(scenario::ParseUtc("2000-02-29T00:00:00Z"));
  std::string why;
  EXPECT_FALSE(scenario::ParseUtc("2023-02-29T00:00:00Z", &why));
  EXPECT_EQ(why, "February 2023 has days 1 to 28");
  EXPECT_FALSE(scenario::ParseUtc("1900-02-29T00:00:00Z"));
  EXPECT_FALSE(scenario::ParseUtc("2100-02-29T00:00:00Z"));
  EXPECT_FALSE(scenario::ParseUtc("2023-04-31T00:00:00Z", &why));
  EXPECT_EQ(why, "April 2023 has days 1 to 30");
  EXPECT_TRUE(scenario::ParseUtc("2023-12-31T23:59:60.5Z"));  // a leap second
}

TEST(ParseUtc, FieldsAreDigitsInTheirPlaces) {
  const auto t = scenario::ParseUtc("2026-12-17T20:05:07.25Z");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->year, 2026);
  EXPECT_EQ(t->month, 12);
  EXPECT_EQ(t->day, 17);
  EXPECT_EQ(t->hour, 20);
  EXPECT_EQ(t->minute, 5);
  EXPECT_DOUBLE_EQ(t->second, 7.25);
  for (const char* bad :
       {"2026-12-17T-1:00:00Z", "2026-12-17T20:-1:00Z", "2026-12-17T20:00:1e1Z",
        "2026-12-17T24:00:00Z", "2026-12-17T20:60:00Z", "2026-12-17T20:00:61Z",
        "2026-12-17T20:00:00", "2026-12-17T20:00:00Zx", "2026-12-17T20:00:00.Z",
        "2026-13-01T00:00:00Z", "2026-00-01T00:00:00Z", "2026-01-00T00:00:00Z",
        "1899-12-31T23:59:59Z", "2101-01-01T00:00:00Z", " 2026-12-17T20:00:00Z", ""}) {
    EXPECT_FALSE(scenario::ParseUtc(bad)) << bad;
  }
}

// A run directory recognised by its files (no marker) owns only the names rocket6 wrote
// before markers existed: the user's trajectory.kml and columns.png there are kept.
TEST(OutputPlace, PreMarkerRunOwnsOnlyItsOldNames) {
  const ScratchDir d;
  const std::string dir = (d / "legacy").string();
  d.Write("legacy/trajectory.csv", "time_s\n0\n");
  d.Write("legacy/summary.json", "{}\n");
  ASSERT_EQ(output::KindOfDirectory(dir), output::ResultKind::kRun);
  EXPECT_TRUE(output::OwnsFile(dir, output::ResultKind::kRun, "trajectory.png"));
  EXPECT_FALSE(output::OwnsFile(dir, output::ResultKind::kRun, "trajectory.kml"));
  EXPECT_FALSE(output::OwnsFile(dir, output::ResultKind::kRun, "columns.png"));
  EXPECT_EQ(output::CheckResultDirectory(dir, output::ResultKind::kRun, {}, false),
            output::Place::kOurs);
  d.Write("legacy/trajectory.kml", "<kml/>\n");
  EXPECT_NE(InputErrorOf([&] {
              output::CheckResultDirectory(dir, output::ResultKind::kRun, {}, false);
            }).find("holds files rocket6 did not write (trajectory.kml)"),
            std::string::npos);
  // Marked, the same names are rocket6's.
  d.Write("legacy/.rocket6", output::MarkerText(output::ResultKind::kRun));
  EXPECT_TRUE(output::OwnsFile(dir, output::ResultKind::kRun, "trajectory.kml"));
  EXPECT_EQ(output::CheckResultDirectory(dir, output::ResultKind::kRun, {}, false),
            output::Place::kOurs);
}

// --overwrite writes beside the user's files, never over an input among rocket6's names.
TEST(OutputPlace, OverwriteNeverReplacesAnInput) {
  const ScratchDir d;
  const std::string dir = (d / "run").string();
  d.Write("run/.rocket6", output::MarkerText(output::ResultKind::kRun));
  const std::string input = d.Write("run/scenario_effective.yaml", "name: x\n");
  d.Write("run/notes.txt", "mine\n");
  const std::string message = InputErrorOf(
      [&] { output::CheckResultDirectory(dir, output::ResultKind::kRun, {input}, true); });
  EXPECT_NE(message.find("holds the input " + input + ", which the run would write over"),
            std::string::npos)
      << message;
  // An input in a folder below is no name of the run's: --overwrite writes beside it.
  const std::string below = d.Write("run/scen/s.yaml", "name: x\n");
  EXPECT_EQ(output::CheckResultDirectory(dir, output::ResultKind::kRun, {below}, true),
            output::Place::kShared);
}

TEST(OutputPlace, CurrentDirectoryRefusedForARun) {
  const ScratchDir d;
  const fs::path before = fs::current_path();
  fs::create_directories(d / "here");
  fs::current_path(d / "here");
  const std::string message =
      InputErrorOf([&] { output::CheckResultDirectory(".", output::ResultKind::kRun, {}, false); });
  const std::string parent = InputErrorOf(
      [&] { output::CheckResultDirectory(d.str(), output::ResultKind::kRun, {}, true); });
  fs::current_path(before);
  EXPECT_NE(message.find(".: is the current directory"), std::string::npos) << message;
  EXPECT_NE(parent.find("is the current directory (or holds it)"), std::string::npos) << parent;
}

// A FIFO in the marker's place is refused at once: opening it for reading would wait for a
// writer forever (issue 28).
TEST(OutputPlace, MarkerFifoRefusedWithoutBlocking) {
  const ScratchDir d;
  const std::string dir = (d / "run").string();
  d.Write("run/trajectory.csv", "time_s\n0\n");
  ASSERT_EQ(::mkfifo((d / "run/.rocket6").c_str(), 0644), 0);
  auto checked = std::async(std::launch::async,
                            [&] { return InputErrorOf([&] { output::KindOfDirectory(dir); }); });
  ASSERT_EQ(checked.wait_for(std::chrono::seconds(10)), std::future_status::ready)
      << "KindOfDirectory blocked on a FIFO marker";
  EXPECT_NE(checked.get().find("is a FIFO"), std::string::npos);
}

TEST(OutputPlace, CheckOutputFileRefusesWhatItMustNotReplace) {
  const ScratchDir d;
  const std::string mine = d.Write("notes.yaml", "mine\n");
  EXPECT_NE(InputErrorOf([&] {
              output::CheckOutputFile(mine, {}, false, "translated scenario");
            }).find("exists: refusing to replace it with the translated scenario"),
            std::string::npos);
  EXPECT_EQ(InputErrorOf([&] { output::CheckOutputFile(mine, {}, true, "x"); }), "");
  EXPECT_NE(
      InputErrorOf([&] { output::CheckOutputFile(mine, {mine}, true, "x"); }).find("is the input"),
      std::string::npos);
  EXPECT_NE(InputErrorOf([&] {
              output::CheckOutputFile((d / "nodir/x.yaml").string(), {}, false, "x");
            }).find("does not exist"),
            std::string::npos);
  fs::create_symlink(mine, d / "link.yaml");
  EXPECT_NE(InputErrorOf([&] {
              output::CheckOutputFile((d / "link.yaml").string(), {}, true, "x");
            }).find("is a symbolic link, not a regular file"),
            std::string::npos);
}

// The file matplotlib writes: .png appended to a name without an extension.
TEST(Plot, FigureFileIsTheFileMatplotlibWrites) {
  EXPECT_EQ(output::FigureFile("pl3/fig"), "pl3/fig.png");
  EXPECT_EQ(output::FigureFile("pl3/fig.png"), "pl3/fig.png");
  EXPECT_EQ(output::FigureFile("a.SVG"), "a.SVG");
  EXPECT_EQ(output::FigureFile("a.pdf"), "a.pdf");
  EXPECT_NE(InputErrorOf([] { output::FigureFile("a.v2"); }).find("'.v2' is no figure format"),
            std::string::npos);
  EXPECT_NE(InputErrorOf([] { output::FigureFile("dir/"); }).find("names a directory"),
            std::string::npos);
}

// rows = end_time / record_period + 1 at kTrajectoryBytesPerValue a value: a 10^7 s run
// recorded every 0.1 s with all 84 columns is ~109 GB; the shipped 200 s ascent is not warned.
TEST(Runner, TrajectorySizeWarnedBeforeTheFlight) {
  const std::string sphere =
      std::string(ROCKET6_SOURCE_DIR) + "/scenarios/nesc/atmos_06_sphere_drag.yaml";
  const auto load = [&](const std::string& end) {
    return scenario::LoadScenario(sphere, {"simulation.end_time_s=" + end}).scenario;
  };
  EXPECT_FALSE(runner::TrajectorySizeWarning(load("200")));
  const auto w = runner::TrajectorySizeWarning(load("10000000"));
  ASSERT_TRUE(w);
  EXPECT_NE(w->find("about 109 GB (100000001 rows of 84 columns"), std::string::npos) << *w;
}

}  // namespace
}  // namespace rocket6
