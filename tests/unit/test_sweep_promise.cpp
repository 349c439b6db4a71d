// rocket6 sweep keeps the promise (issue 28): the axes as documented (START:STOP:COUNT with
// COUNT >= 2, both ends exact; a list of values without brackets), the grid computed point by
// point (row-major, the limit of 10^6 points stated), and a --resume that checks every line of
// an existing sweep.csv before it changes a byte. References: the rules of src/sweep/sweep.hpp;
// the files are compared byte for byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "runner/commands.hpp"
#include "sanitized.hpp"
#include "scratch_dir.hpp"
#include "sweep/sweep.hpp"

namespace rocket6 {
namespace {

const std::string kSource = ROCKET6_SOURCE_DIR;
const std::string kIdeal = kSource + "/scenarios/slv_insertion_ideal.yaml";

std::string InputErrorOf(const std::string& option) {
  try {
    sweep::ParseAxis(option);
  } catch (const core::InputError& e) {
    return e.what();
  }
  return "";
}

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SweepAxis, CountTwoIsBothEnds) {
  const sweep::Axis a = sweep::ParseAxis("k=0:100:2");
  EXPECT_EQ(a.key, "k");
  EXPECT_EQ(a.values, (std::vector<std::string>{"0", "100"}));
  EXPECT_EQ(sweep::ParseAxis("k=0:1:5").values,
            (std::vector<std::string>{"0", "0.25", "0.5", "0.75", "1"}));
}

TEST(SweepAxis, CountOneIsRefusedSayingWhy) {
  // COUNT 1 flew STOP alone (START dropped).
  EXPECT_EQ(InputErrorOf("k=0:100:1"),
            "--vary k=0:100:1: COUNT '1' is not a whole number in [2, 100000] (a range holds "
            "both START and STOP; one value is KEY=V)");
  EXPECT_NE(InputErrorOf("k=0:100:0").find("COUNT '0'"), std::string::npos);
  EXPECT_NE(InputErrorOf("k=0:100:100001").find("[2, 100000]"), std::string::npos);
  EXPECT_EQ(sweep::ParseAxis("k=7").values, (std::vector<std::string>{"7"}));
}

TEST(SweepAxis, AVectorInAListIsRefusedWithTheWayThatWorks) {
  const std::string e = InputErrorOf("initial.velocity_ned_mps=[0,1,2]");
  EXPECT_NE(e.find("the value '[0' holds a bracket"), std::string::npos) << e;
  EXPECT_NE(e.find("KEY[0]=..."), std::string::npos) << e;
  EXPECT_NE(InputErrorOf("k={gauss: 1}").find("holds a bracket"), std::string::npos);
}

TEST(SweepGrid, PointAtIsRowMajorWithoutStoringTheGrid) {
  const std::vector<sweep::Axis> axes = {sweep::ParseAxis("a=1,2,3"), sweep::ParseAxis("b=x,y")};
  EXPECT_EQ(sweep::PointCount(axes), 6);
  const std::vector<std::vector<std::size_t>> expected = {{0, 0}, {0, 1}, {1, 0},
                                                          {1, 1}, {2, 0}, {2, 1}};
  EXPECT_EQ(sweep::GridPoints(axes), expected);
  for (int64_t k = 0; k < 6; ++k) EXPECT_EQ(sweep::PointAt(axes, k), expected[k]) << k;
  // The last point of a 10^6 grid, computed alone.
  const std::vector<sweep::Axis> big = {sweep::ParseAxis("a=0:1:1000"),
                                        sweep::ParseAxis("b=0:1:1000")};
  EXPECT_EQ(sweep::PointCount(big), 1000000);
  EXPECT_EQ(sweep::PointAt(big, 999999), (std::vector<std::size_t>{999, 999}));
  EXPECT_EQ(sweep::PointAt(big, 1234), (std::vector<std::size_t>{1, 234}));
}

TEST(SweepGrid, TheLimitIsInTheMessage) {
  const std::vector<sweep::Axis> axes = {sweep::ParseAxis("a=0:1:1001"),
                                         sweep::ParseAxis("b=0:1:1000")};
  try {
    sweep::PointCount(axes);
    FAIL() << "a grid of 1001000 points was accepted";
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--vary: the grid has 1001000 points, more than the 1000000 (10^6) a sweep flies: "
              "split it into several sweeps (--set the other keys)");
  }
}

// A sweep of the ideal scenario's payload at 0 and 100 kg into `out`, resumed.
sweep::SweepOptions Payload(const std::string& out) {
  sweep::SweepOptions o;
  o.spec.source = runner::SourceOf(
      kIdeal, runner::WithStep(testing_support::KickGivenUnderSanitizers({}), 0.005, "heun"), false,
      "original", kSource + "/data");
  o.spec.axes = {sweep::ParseAxis("vehicle.payload_mass_kg=0:100:2")};
  o.out_dir = out;
  o.threads = 1;
  o.resume = true;
  return o;
}

// Each damaged table is refused at its line and left byte for byte as it was; nothing is
// added to the directory (no marker, no lock file in a folder of the user's).
TEST(SweepResume, ADamagedTableIsRefusedBeforeAnyByteChanges) {
  const testing_support::ScratchDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"point,mydata", ":1: its header differs"},            // one line, no newline
      {"point,mydata\n0,1\n1,2", ":1: its header differs"},  // the probe of issue 28
  };
  int n = 0;
  for (const auto& [text, message] : cases) {
    const std::string name = "case" + std::to_string(n++) + "/sweep.csv";
    const std::filesystem::path file = dir.Write(name, text);
    try {
      sweep::RunSweep(Payload(file.parent_path().string()));
      ADD_FAILURE() << text << ": accepted";
    } catch (const core::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file.string() + message), std::string::npos) << e.what();
    }
    EXPECT_EQ(Read(file), text);
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(file.parent_path()),
                            std::filesystem::directory_iterator()),
              1)
        << "something was added beside " << file;
  }
}

}  // namespace
}  // namespace rocket6
