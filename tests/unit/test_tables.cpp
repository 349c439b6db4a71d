// Look-up tables (core/table.hpp), the CADAC table-deck reader (cadac/cadac_tables.hpp), the
// rocket6 table files (scenario/table_files.hpp) and the deck converter (cadac/deck_convert.hpp).
// References: hand computations written next to each value; the original decks in
// ../shared/reference/rocket6g (MODELS.md 9.1-9.4). Tolerances: exact where the value is a
// table entry, 1e-12 where it comes out of interpolation arithmetic.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cadac/cadac_tables.hpp"
#include "cadac/deck_convert.hpp"
#include "config/text_file.hpp"
#include "core/error.hpp"
#include "core/table.hpp"
#include "input_error_of.hpp"
#include "scenario/table_files.hpp"
#include "scratch_dir.hpp"

namespace rocket6 {
namespace {

namespace fs = std::filesystem;
using core::Table1D;
using core::Table2D;
using core::Table3D;

constexpr double kTol = 1e-12;

// ---------------------------------------------------------------------------------------------
// Interpolation.

TEST(Table1D, InterpolatesAndClampsAtBothEnds) {
  const Table1D t({-1.0, 1.0, 5.0}, {4.0, 0.0, 2.0});
  EXPECT_DOUBLE_EQ(t.Eval(0.0), 2.0);  // 4 + (1/2)(0 - 4)
  EXPECT_DOUBLE_EQ(t.Eval(4.0), 1.5);  // 0 + (3/4)(2 - 0)
  EXPECT_EQ(t.Eval(1.0), 0.0);         // a breakpoint: its value exactly
  EXPECT_EQ(t.Eval(-1.0), 4.0);        // first breakpoint
  EXPECT_EQ(t.Eval(5.0), 2.0);         // last breakpoint
  EXPECT_EQ(t.Eval(-3.0), 4.0);        // below: held (the original would extrapolate to 8)
  EXPECT_EQ(t.Eval(1e9), 2.0);         // above: held
  EXPECT_EQ(t.Eval(-std::numeric_limits<double>::infinity()), 4.0);
  EXPECT_EQ(t.Eval(std::numeric_limits<double>::infinity()), 2.0);
}

TEST(Table1D, NanArgumentGivesNan) {
  const Table1D t({0.0, 1.0}, {1.0, 2.0});
  EXPECT_TRUE(std::isnan(t.Eval(std::nan(""))));
  const Table2D t2({0.0, 1.0}, {0.0, 1.0}, {1, 2, 3, 4});
  EXPECT_TRUE(std::isnan(t2.Eval(0.5, std::nan(""))));
}

TEST(Table1D, RepeatedBreakpointIsAStepValuedFromTheRight) {
  // Step at 10: 1 from the left, 5 at 10 and to the right.
  const Table1D t({0.0, 10.0, 10.0, 20.0}, {0.0, 1.0, 5.0, 7.0});
  EXPECT_DOUBLE_EQ(t.Eval(5.0), 0.5);                          // 0 + (5/10)(1 - 0)
  EXPECT_NEAR(t.Eval(std::nextafter(10.0, 0.0)), 1.0, 1e-12);  // just left of the step
  EXPECT_EQ(t.Eval(10.0), 5.0);                                // at the step: value from the right
  EXPECT_DOUBLE_EQ(t.Eval(15.0), 6.0);                         // 5 + (5/10)(7 - 5)
  // A step at the first breakpoint: held below with the left value.
  const Table1D first({0.0, 0.0, 1.0}, {3.0, 4.0, 6.0});
  EXPECT_EQ(first.Eval(-1.0), 3.0);
  EXPECT_EQ(first.Eval(0.0), 4.0);
  EXPECT_DOUBLE_EQ(first.Eval(0.5), 5.0);
  // A step at the last breakpoint: the right value there and above.
  const Table1D last({0.0, 1.0, 1.0}, {0.0, 2.0, 9.0});
  EXPECT_DOUBLE_EQ(last.Eval(0.5), 1.0);
  EXPECT_EQ(last.Eval(1.0), 9.0);
  EXPECT_EQ(last.Eval(2.0), 9.0);
}

TEST(Table1D, OnePointIsConstant) {
  const Table1D t({2.0}, {-3.0});
  EXPECT_EQ(t.Eval(-10.0), -3.0);
  EXPECT_EQ(t.Eval(2.0), -3.0);
  EXPECT_EQ(t.Eval(10.0), -3.0);
}

TEST(Breakpoints, RulesAreEnforced) {
  using core::FindBreakpointProblem;
  EXPECT_FALSE(FindBreakpointProblem(std::vector<double>{0.0}));
  EXPECT_FALSE(FindBreakpointProblem(std::vector<double>{0.0, 1.0, 1.0, 2.0}));
  const auto empty = FindBreakpointProblem(std::vector<double>{});
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->message, "no breakpoints");
  const auto down = FindBreakpointProblem(std::vector<double>{0.0, 2.0, 1.0});
  ASSERT_TRUE(down);
  EXPECT_EQ(down->index, 2u);
  EXPECT_EQ(down->message, "breakpoints must be ascending, but 1 follows 2");
  const auto triple = FindBreakpointProblem(std::vector<double>{0.0, 3.0, 3.0, 3.0});
  ASSERT_TRUE(triple);
  EXPECT_EQ(triple->index, 3u);
  const auto nan = FindBreakpointProblem(std::vector<double>{0.0, std::nan("")});
  ASSERT_TRUE(nan);
  EXPECT_EQ(nan->index, 1u);
  // The constructors assert the same rules (the loaders check them first).
  EXPECT_THROW(Table1D({1.0, 0.0}, {1.0, 2.0}), core::InternalError);
  EXPECT_THROW(Table2D({0.0, 1.0}, {0.0, 1.0}, {1.0, 2.0, 3.0}), core::InternalError);
}

TEST(Table2D, BilinearAgainstHandValues) {
  // x1 = 0, 1, 3 (rows); x2 = 10, 20 (columns).
  const Table2D t({0.0, 1.0, 3.0}, {10.0, 20.0},
                  {1.0, 2.0,  //
                   3.0, 5.0,  //
                   7.0, 11.0});
  // (0.5, 15): along x1 at x2=10: 1 + .5(3-1) = 2; at x2=20: 2 + .5(5-2) = 3.5;
  // along x2: 2 + .5(3.5-2) = 2.75.
  EXPECT_NEAR(t.Eval(0.5, 15.0), 2.75, kTol);
  // (2, 12): f1 = .5 on [1, 3]: 3 + .5(7-3) = 5 and 5 + .5(11-5) = 8; f2 = .2: 5 + .2(3) = 5.6.
  EXPECT_NEAR(t.Eval(2.0, 12.0), 5.6, kTol);
  // On a grid line x1 = 1: 3 + .75(5-3) = 4.5.
  EXPECT_NEAR(t.Eval(1.0, 17.5), 4.5, kTol);
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 2; ++j) EXPECT_EQ(t.Eval(t.x1()[i], t.x2()[j]), t.At(i, j));
  }
  // Clamped on each side and at the corners.
  EXPECT_NEAR(t.Eval(-5.0, 15.0), 1.5, kTol);  // x1 held at 0: 1 + .5(2-1)
  EXPECT_NEAR(t.Eval(10.0, 15.0), 9.0, kTol);  // x1 held at 3: 7 + .5(11-7)
  EXPECT_NEAR(t.Eval(0.5, 0.0), 2.0, kTol);    // x2 held at 10
  EXPECT_NEAR(t.Eval(0.5, 99.0), 3.5, kTol);   // x2 held at 20
  EXPECT_EQ(t.Eval(-1.0, -1.0), 1.0);
  EXPECT_EQ(t.Eval(-1.0, 99.0), 2.0);
  EXPECT_EQ(t.Eval(9.0, -1.0), 7.0);
  EXPECT_EQ(t.Eval(9.0, 99.0), 11.0);
}

TEST(Table3D, LayoutAndTrilinearHandValue) {
  // v = i1 + 2 i2 + 4 i3 on the unit cube, stored at (i1 n2 + i2) n3 + i3.
  const Table3D t({0.0, 1.0}, {0.0, 1.0}, {0.0, 1.0}, {0, 4, 2, 6, 1, 5, 3, 7});
  EXPECT_EQ(t.Eval(1.0, 0.0, 0.0), 1.0);
  EXPECT_EQ(t.Eval(0.0, 1.0, 0.0), 2.0);
  EXPECT_EQ(t.Eval(0.0, 0.0, 1.0), 4.0);
  EXPECT_NEAR(t.Eval(0.5, 0.25, 0.75), 4.0, kTol);  // .5 + 2(.25) + 4(.75)
  EXPECT_EQ(t.Eval(-1.0, -1.0, -1.0), 0.0);
  EXPECT_EQ(t.Eval(2.0, 2.0, 2.0), 7.0);
  EXPECT_NEAR(t.Eval(0.5, 3.0, -2.0), 2.5, kTol);  // x2 held at 1, x3 at 0: .5 + 2
}

TEST(Table3D, ReproducesAMultilinearFunctionAndClamps) {
  // Trilinear interpolation is exact for f = a + bx + cy + dz + exy + fxz + gyz + hxyz.
  const auto f = [](double x, double y, double z) {
    return 1 + 2 * x - 3 * y + 0.5 * z + 0.25 * x * y - x * z + 2 * y * z + 0.125 * x * y * z;
  };
  const std::vector<double> x = {0.0, 1.0, 4.0}, y = {-1.0, 2.0}, z = {0.0, 5.0, 6.0};
  std::vector<double> v;
  for (double a : x)
    for (double b : y)
      for (double c : z) v.push_back(f(a, b, c));
  const Table3D t(x, y, z, v);
  for (const auto& p : std::vector<std::array<double, 3>>{
           {0.3, 0.1, 2.5}, {2.0, -0.5, 5.5}, {3.9, 1.9, 0.1}, {1.0, 0.0, 5.0}}) {
    EXPECT_NEAR(t.Eval(p[0], p[1], p[2]), f(p[0], p[1], p[2]), kTol);
  }
  EXPECT_NEAR(t.Eval(-3.0, 0.5, 1.0), f(0.0, 0.5, 1.0), kTol);
  EXPECT_NEAR(t.Eval(2.0, 10.0, 1.0), f(2.0, 2.0, 1.0), kTol);
  EXPECT_NEAR(t.Eval(2.0, 0.5, 60.0), f(2.0, 0.5, 6.0), kTol);
  EXPECT_EQ(t.Eval(9.0, 9.0, 9.0), f(4.0, 2.0, 6.0));
}

// ---------------------------------------------------------------------------------------------
// Helpers for files.

std::string SharedDeck(const std::string& name) {
  const fs::path p = fs::path(ROCKET6_SHARED_DIR) / "reference" / "rocket6g" / name;
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p.string() : std::string();
}

#define REQUIRE_SHARED_DECK(var, name)                                                     \
  const std::string var = SharedDeck(name);                                                \
  if (var.empty()) {                                                                       \
    GTEST_SKIP() << "reference deck " << name << " not found under " << ROCKET6_SHARED_DIR \
                 << "/reference/rocket6g (set -DROCKET6_SHARED_DIR=...)";                  \
  }

std::string ShippedFile(const std::string& name) {
  return (fs::path(ROCKET6_SOURCE_DIR) / "data" / "slv" / name).string();
}

std::string ReadText(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using testing_support::InputErrorOf;

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = std::make_unique<testing_support::ScratchDir>();
    dir_ = scratch_->path();
  }
  void TearDown() override { scratch_.reset(); }
  std::string Write(const std::string& name, const std::string& text) {
    return scratch_->Write(name, text);
  }
  std::unique_ptr<testing_support::ScratchDir> scratch_;
  fs::path dir_;
};

// Evaluates a deck table at each of its grid points through core tables; every value must come
// back exactly. At a repeated breakpoint the table gives the second copy's value.
void ExpectEveryBreakpointReproduced(const cadac::NamedTable& t) {
  const auto last_copy = [](const std::vector<double>& x, std::size_t i) {
    while (i + 1 < x.size() && x[i + 1] == x[i]) ++i;
    return i;
  };
  if (t.dimension == 1) {
    const Table1D table(t.breakpoints[0], t.values);
    for (std::size_t i = 0; i < t.values.size(); ++i) {
      EXPECT_EQ(table.Eval(t.breakpoints[0][i]), t.values[last_copy(t.breakpoints[0], i)])
          << t.name << " at " << t.breakpoints[0][i];
    }
  } else {
    ASSERT_EQ(t.dimension, 2) << t.name;
    const auto& x1 = t.breakpoints[0];
    const auto& x2 = t.breakpoints[1];
    const Table2D table(x1, x2, t.values);
    for (std::size_t i = 0; i < x1.size(); ++i) {
      for (std::size_t j = 0; j < x2.size(); ++j) {
        EXPECT_EQ(table.Eval(x1[i], x2[j]),
                  t.values[last_copy(x1, i) * x2.size() + last_copy(x2, j)])
            << t.name << " at " << x1[i] << ", " << x2[j];
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The CADAC reader on the reference decks.

const std::vector<double> kMach = {0.05, 0.3, 0.6, 0.8, 0.95, 1.05, 1.2,  1.6, 2.0,
                                   3.0,  4.5, 6.0, 9.0, 12.0, 15.0, 20.0, 25.0};
const std::vector<double> kAlphaDeg = {0, 2, 4, 6, 8, 10, 12, 18, 22, 26, 30};

TEST(CadacDeck, ReadsTheSlvAeroDeck) {
  REQUIRE_SHARED_DECK(path, "aero_deck_SLV.asc");
  const cadac::CadacTableDeck deck = cadac::ReadCadacTableDeck(path);
  EXPECT_EQ(deck.title, "ROCKET6 Generic three-stage rocket booster");
  ASSERT_EQ(deck.tables.size(), 18u);
  for (const auto& t : deck.tables) {
    EXPECT_EQ(t.breakpoints[0], kMach) << t.name;
    if (t.dimension == 2) {
      EXPECT_EQ(t.breakpoints[1], kAlphaDeg) << t.name;
      EXPECT_EQ(t.values.size(), 17u * 11u) << t.name;
    } else {
      EXPECT_EQ(t.values.size(), 17u) << t.name;
    }
  }
  // MODELS.md 9.3's example values.
  const cadac::NamedTable* ca0 = deck.Find("ca0slv3_vs_mach");
  ASSERT_NE(ca0, nullptr);
  EXPECT_EQ(ca0->dimension, 1);
  EXPECT_EQ(ca0->line, 13);
  EXPECT_EQ(ca0->comment, "axial force coefficient; 17 rows of Mach (X1)");
  EXPECT_EQ(ca0->values[0], 0.2295);
  EXPECT_EQ(ca0->values[6], 1.0428);
  EXPECT_EQ(ca0->values[16], 0.3636);
  const cadac::NamedTable* cn0 = deck.Find("cn0slv3_vs_mach_alpha");
  ASSERT_NE(cn0, nullptr);
  EXPECT_EQ(cn0->dimension, 2);
  const std::vector<double> row0(cn0->values.begin(), cn0->values.begin() + 11);
  EXPECT_EQ(row0, (std::vector<double>{0.0, 0.0715, 0.1546, 0.2488, 0.3536, 0.4685, 0.5929, 1.0162,
                                       1.3335, 1.6703, 2.0214}));
  EXPECT_EQ(deck.Find("clmqslv1_vs_mach")->values.back(), -0.0287);
  EXPECT_EQ(deck.Find("nonexistent"), nullptr);
}

TEST(CadacDeck, ReadsTheWallopsWeatherDeckWithItsRepeatedBreakpoint) {
  REQUIRE_SHARED_DECK(path, "weather_deck_Wallops.asc");
  const cadac::CadacTableDeck deck = cadac::ReadCadacTableDeck(path);
  EXPECT_EQ(deck.title, "Wallops Island, VA, January Weather Deck (expanded)");
  ASSERT_EQ(deck.tables.size(), 5u);
  const std::vector<std::string> names = {"density", "pressure", "temperature", "speed",
                                          "direction"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(deck.tables[i].name, names[i]);
  const cadac::NamedTable& temp = deck.tables[2];
  EXPECT_EQ(temp.breakpoints[0], (std::vector<double>{0, 2000, 5000, 10000, 20000, 30000, 30000,
                                                      40000, 50000, 60000, 70000, 80000, 100000}));
  EXPECT_EQ(temp.values,
            (std::vector<double>{18, 5, -15, -48, -58, -46.5, -46.5, -25, -5, -28, -55, -75, -90}));
  EXPECT_EQ(deck.tables[0].values,
            (std::vector<double>{1.10, 0.90, 0.70, 0.40, 0.08, 0.018, 0.004, 0.0}));
  // The last table ends without a newline at the end of the file.
  EXPECT_EQ(deck.tables[4].values.back(), -90.0);
}

TEST(CadacDeck, EveryBreakpointOfTheReferenceDecksReproducesTheDeckValue) {
  REQUIRE_SHARED_DECK(aero, "aero_deck_SLV.asc");
  REQUIRE_SHARED_DECK(weather, "weather_deck_Wallops.asc");
  for (const auto& file : {aero, weather}) {
    for (const auto& t : cadac::ReadCadacTableDeck(file).tables) ExpectEveryBreakpointReproduced(t);
  }
}

TEST(CadacDeck, ReadsTwoAndThreeDimensionalLayouts) {
  // 2-D with more x2 than x1 breakpoints: the last row carries only x2[2].
  const cadac::CadacTableDeck d2 = cadac::ParseCadacTableDeck(
      "2DIM t\nNX1 2 NX2 3\n0  10  1 2 3\n1  20  4 5 6\n   30\n", "d2.asc");
  ASSERT_EQ(d2.tables.size(), 1u);
  EXPECT_EQ(d2.tables[0].breakpoints[0], (std::vector<double>{0, 1}));
  EXPECT_EQ(d2.tables[0].breakpoints[1], (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(d2.tables[0].values, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  // 3-D: row r holds x1[r], x2[r], x3[r], then n2 blocks of n3 values.
  const cadac::CadacTableDeck d3 = cadac::ParseCadacTableDeck(
      "TITLE three\n3DIM t  // cube\nNX1 2 NX2 2 NX3 2\n0 0 0  0 4 2 6\n1 1 1  1 5 3 7\n",
      "d3.asc");
  const cadac::NamedTable& t = d3.tables[0];
  EXPECT_EQ(d3.title, "three");
  EXPECT_EQ(t.dimension, 3);
  const Table3D table(t.breakpoints[0], t.breakpoints[1], t.breakpoints[2], t.values);
  EXPECT_EQ(table.Eval(1, 0, 0), 1.0);
  EXPECT_EQ(table.Eval(0, 1, 0), 2.0);
  EXPECT_EQ(table.Eval(0, 0, 1), 4.0);
  // CRLF line ends, tabs, '+' signs, exponents and comments are fine.
  const cadac::CadacTableDeck crlf = cadac::ParseCadacTableDeck(
      "TITLE  spaced   title  // c\r\n\r\n1DIM a\r\nNX1 2\t// c\r\n0\t+1e1\r\n1 -2.5E-1 // c\r\n",
      "crlf.asc");
  EXPECT_EQ(crlf.title, "spaced   title");
  EXPECT_EQ(crlf.tables[0].values, (std::vector<double>{10.0, -0.25}));
}

struct BadDeck {
  const char* what;
  const char* text;
  const char* message;  // the whole beginning of e.what(): file:line[:column]: [table: ]...
};

void PrintTo(const BadDeck& b, std::ostream* os) { *os << b.what; }

class CadacDeckRejects : public ::testing::TestWithParam<BadDeck> {};

TEST_P(CadacDeckRejects, WithFileLineAndWhatWasExpected) {
  const BadDeck& bad = GetParam();
  const std::string text(bad.text, bad.text + std::char_traits<char>::length(bad.text));
  const std::string message = InputErrorOf([&] { cadac::ParseCadacTableDeck(text, "bad.asc"); });
  ASSERT_FALSE(message.empty()) << bad.what << ": accepted";
  EXPECT_EQ(message.substr(0, std::string(bad.message).size()), bad.message)
      << bad.what << ": got\n  " << message;
}

INSTANTIATE_TEST_SUITE_P(
    BadDecks, CadacDeckRejects,
    ::testing::Values(
        BadDeck{"unknown table keyword", "TITLE t\n4DIM a\nNX1 1\n0 1\n",
                "bad.asc:2:1: unknown table keyword '4DIM': expected 1DIM, 2DIM or 3DIM"},
        BadDeck{"text between tables", "1DIM a\nNX1 1\n0 1\nTABLE b\n",
                "bad.asc:4:1: a: expected the next table ('1DIM name', '2DIM name' or '3DIM "
                "name') or the end of the file, got 'TABLE'"},
        BadDeck{"wrong size keyword", "2DIM a\nNX1 2 NX3 2\n",
                "bad.asc:2:7: a: expected NX2 (the size line of a 2DIM table is 'NX1 n1 NX2 "
                "n2'), got 'NX3'"},
        BadDeck{"size missing for an axis", "2DIM a\nNX1 2\n",
                "bad.asc:2: a: a 2DIM table needs the size line 'NX1 n1 NX2 n2': NX2 is missing"},
        BadDeck{"row too short", "1DIM a\nNX1 2\n0 1\n1\n",
                "bad.asc:4: a: row 2 of 2: expected 2 numbers (x1 breakpoint and 1 value), "
                "found 1"},
        BadDeck{"row too long", "2DIM a\nNX1 2 NX2 2\n0 0 1 2 3\n1 1 3 4\n",
                "bad.asc:3:9: a: row 1 of 2: expected 4 numbers (x1 breakpoint, x2 breakpoint "
                "and 2 values), found 5"},
        BadDeck{"not a number", "1DIM a\nNX1 2\n0 1\n1 x2\n",
                "bad.asc:4:3: a: expected a number (value 1 of row 2), got 'x2'"},
        BadDeck{"not finite", "1DIM a\nNX1 1\n0 nan\n",
                "bad.asc:3:3: a: expected a finite number (value 1 of row 1), got 'nan'"},
        BadDeck{"out of range", "1DIM a\nNX1 1\n1e999 0\n",
                "bad.asc:3:1: a: number '1e999' is out of range for a double (x1 breakpoint 1)"},
        BadDeck{"breakpoints descending", "1DIM a\nNX1 3\n0 1\n2 2\n1 3\n",
                "bad.asc:5:1: a: x1: breakpoints must be ascending, but 1 follows 2"},
        BadDeck{"x2 breakpoints descending", "2DIM a\nNX1 2 NX2 2\n0 5 1 2\n1 4 3 4\n",
                "bad.asc:4:3: a: x2: breakpoints must be ascending, but 4 follows 5"},
        BadDeck{"breakpoint three times", "1DIM a\nNX1 3\n1 1\n1 2\n1 3\n",
                "bad.asc:5:1: a: x1: breakpoint 1 appears three times; a breakpoint may repeat "
                "only once (a step)"},
        BadDeck{"NX of zero", "1DIM a\nNX1 0\n",
                "bad.asc:2:5: a: NX1 0: a table needs at least 1 breakpoint"},
        BadDeck{"absurd NX", "1DIM a\nNX1 1000000000\n",
                "bad.asc:2:5: a: NX1 '1000000000' is too large: at most 100000 breakpoints per "
                "axis"},
        BadDeck{"huge NX overflowing", "1DIM a\nNX1 99999999999999999999999\n",
                "bad.asc:2:5: a: NX1 '99999999999999999999999' is too large"},
        BadDeck{"negative NX", "1DIM a\nNX1 -3\n",
                "bad.asc:2:5: a: expected a whole number of breakpoints after NX1, got '-3'"},
        BadDeck{"one-point second axis", "2DIM a\nNX1 2 NX2 1\n",
                "bad.asc:2:11: a: NX2 1: a 2DIM table needs at least 2 breakpoints on each axis "
                "after the first"},
        BadDeck{"too many values in all", "3DIM a\nNX1 1000 NX2 1000 NX3 100\n",
                "bad.asc:2:1: a: 1000 x 1000 x 100 values are too many: at most 10000000 per "
                "table"},
        BadDeck{"text after the sizes", "1DIM a\nNX1 1 rows\n",
                "bad.asc:2:7: a: unexpected 'rows' after the sizes of a 1DIM table 'NX1 n1' "
                "(comments start with //)"},
        BadDeck{"truncated in the rows", "TITLE t\n1DIM a\nNX1 3\n0 1\n1 2",
                "bad.asc:5: a: file ends after 2 of the 3 rows this table declares (NX1 3); "
                "expected row 3: x1 breakpoint and 1 value"},
        BadDeck{"truncated before the sizes", "1DIM a\n",
                "bad.asc:1: a: file ends before the size line 'NX1 n1' of this 1DIM table"},
        BadDeck{"next table too early", "1DIM a\nNX1 3\n0 1\n1DIM b\nNX1 1\n0 1\n",
                "bad.asc:4:1: a: the table has only 1 of the 3 rows it declares (NX1 3)"},
        BadDeck{"extra row", "1DIM a\nNX1 1\n0 1\n1 2\n",
                "bad.asc:4:1: a: more rows than the table's size line declares"},
        BadDeck{"binary header",
                "\x7f"
                "ELF\x02\x01\x01",
                "bad.asc:1:1: not a text file (control character 0x7f)"},
        BadDeck{"duplicate table name", "1DIM a\nNX1 1\n0 1\n1DIM a\nNX1 1\n0 1\n",
                "bad.asc:4:6: a: duplicate table name (first defined at line 1)"},
        BadDeck{"no tables", "TITLE t\nonly text\n",
                "bad.asc:2: no tables found: expected a line '1DIM name', '2DIM name' or "
                "'3DIM name'"},
        BadDeck{"empty file", "", "bad.asc: no tables found"},
        BadDeck{"DIM in free text", "TITLE t\nsee the 2DIM tables\n1DIM a\nNX1 1\n0 1\n",
                "bad.asc:2:10: the word DIM may appear only in a table keyword"},
        BadDeck{"DIM in a comment", "1DIM a\nNX1 1  // DIMENSIONLESS\n0 1\n",
                "bad.asc:2:11: the word DIM may appear only in a table keyword"},
        BadDeck{"second TITLE", "TITLE a\nTITLE b\n1DIM a\nNX1 1\n0 1\n",
                "bad.asc:2:1: TITLE: second TITLE line (the first is line 1)"},
        BadDeck{"bad table name", "1DIM 9a\n",
                "bad.asc:1:6: table name '9a' must be letters, digits and underscores"},
        BadDeck{"text after the table name", "1DIM a b\n",
                "bad.asc:1:8: a: unexpected 'b' after the table name (comments start with //)"},
        BadDeck{"table name missing", "2DIM\n", "bad.asc:1:1: expected a table name after 2DIM"}),
    [](const ::testing::TestParamInfo<BadDeck>& info) {
      std::string name = info.param.what;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(CadacDeck, RejectsNulBytes) {
  const char kText[] = "TITLE t\n1DIM a\nNX1 1\n0 1\0\x01\n";
  const std::string text(kText, sizeof(kText) - 1);
  EXPECT_EQ(InputErrorOf([&] { cadac::ParseCadacTableDeck(text, "bad.asc"); }),
            "bad.asc:4:4: not a text file (contains a NUL byte)");
}

TEST(CadacDeck, MissingFileAndDirectoryAreInputErrors) {
  EXPECT_EQ(InputErrorOf([] { cadac::ReadCadacTableDeck("/nonexistent/deck.asc"); }),
            "/nonexistent/deck.asc: CADAC table deck not found");
  const testing_support::ScratchDir scratch;
  const std::string dir = scratch.str();
  EXPECT_EQ(InputErrorOf([&] { cadac::ReadCadacTableDeck(dir); }),
            dir + ": is a directory, expected a CADAC table deck");
}

// ---------------------------------------------------------------------------------------------
// The shipped table files (data/slv): always in the repository.

TEST(ShippedTables, AeroDeckUnitsAndHandComputedMidPoints) {
  const scenario::TableSet set = scenario::LoadTableFile(ShippedFile("aero_deck.yaml"));
  EXPECT_EQ(set.source_file(), "aero_deck_SLV.asc");
  EXPECT_EQ(set.title(), "ROCKET6 Generic three-stage rocket booster");
  EXPECT_NE(set.note().find("rocket6"), std::string::npos);
  ASSERT_EQ(set.tables().size(), 18u);
  const scenario::AxisSpec mach{"mach", "-"}, alpha{"alpha_deg", "deg"};
  for (const char* n : {"slv3", "slv2", "slv1"}) {
    const std::string c = n;
    EXPECT_NO_THROW(set.Require1D("ca0" + c + "_vs_mach", mach, "-"));
    EXPECT_NO_THROW(set.Require1D("caa" + c + "_vs_mach", mach, "per_deg"));
    EXPECT_NO_THROW(set.Require1D("ca0b" + c + "_vs_mach", mach, "-"));
    EXPECT_NO_THROW(set.Require2D("cn0" + c + "_vs_mach_alpha", mach, alpha, "-"));
    EXPECT_NO_THROW(set.Require2D("clm0" + c + "_vs_mach_alpha", mach, alpha, "-"));
    EXPECT_NO_THROW(set.Require1D("clmq" + c + "_vs_mach", mach, "per_rad"));
  }
  const Table1D& ca0 = set.Require1D("ca0slv3_vs_mach", mach, "-");
  // Mach 1.1 between 1.05 (0.9709) and 1.20 (1.0428): 0.9709 + (0.05/0.15)(0.0719) = 0.99486667.
  EXPECT_NEAR(ca0.Eval(1.1), 0.9709 + (1.0428 - 0.9709) / 3.0, kTol);
  EXPECT_NEAR(ca0.Eval(1.1), 0.994866666666667, 1e-12);
  EXPECT_EQ(ca0.Eval(0.0), 0.2295);   // clamped below Mach 0.05 (the original: 0.2338)
  EXPECT_EQ(ca0.Eval(30.0), 0.3636);  // held above Mach 25
  const Table2D& cn0 = set.Require2D("cn0slv3_vs_mach_alpha", mach, alpha, "-");
  // cn0slv3 at Mach 1.0, alpha 3 deg: rows Mach 0.95 (alpha 2: 0.0648, 4: 0.1429) and 1.05
  // (0.0659, 0.1491); f_mach = 0.5, f_alpha = 0.5:
  //   alpha 2: 0.0648 + 0.5 (0.0011) = 0.06535;  alpha 4: 0.1429 + 0.5 (0.0062) = 0.1460;
  //   0.06535 + 0.5 (0.1460 - 0.06535) = 0.105675.
  EXPECT_NEAR(cn0.Eval(1.0, 3.0), 0.105675, kTol);
  EXPECT_EQ(cn0.Eval(0.05, 40.0), 2.0214);  // alpha held at 30 deg
  EXPECT_EQ(cn0.Eval(0.0, 30.0), 2.0214);   // and Mach at 0.05
  const Table2D& clm0 = set.Require2D("clm0slv3_vs_mach_alpha", mach, alpha, "-");
  // clm0slv3 at Mach 2.25, alpha 19 deg: rows Mach 2 (alpha 18: 1.1641, 22: 1.2952) and Mach 3
  // (0.9286, 1.0447); f_mach = 0.25, f_alpha = 0.25:
  //   alpha 18: 1.1641 + 0.25 (0.9286 - 1.1641) = 1.105225;
  //   alpha 22: 1.2952 + 0.25 (1.0447 - 1.2952) = 1.232575;
  //   1.105225 + 0.25 (1.232575 - 1.105225) = 1.1370625.
  EXPECT_NEAR(clm0.Eval(2.25, 19.0), 1.1370625, kTol);
  // clmqslv3 at Mach 0.7 between 0.6 (-0.3060) and 0.8 (-0.3852): -0.3060 + 0.5 (-0.0792).
  EXPECT_NEAR(set.Require1D("clmqslv3_vs_mach", mach, "per_rad").Eval(0.7), -0.3456, kTol);
}

TEST(ShippedTables, WeatherDeckUnitsAndHandComputedValues) {
  const scenario::TableSet set = scenario::LoadTableFile(ShippedFile("weather_wallops.yaml"));
  EXPECT_EQ(set.source_file(), "weather_deck_Wallops.asc");
  const scenario::AxisSpec alt{"alt_m", "m"};
  const Table1D& rho = set.Require1D("density", alt, "kg/m^3");
  const Table1D& p = set.Require1D("pressure", alt, "Pa");
  const Table1D& t = set.Require1D("temperature", alt, "degC");
  const Table1D& speed = set.Require1D("speed", alt, "m/s");
  const Table1D& dir = set.Require1D("direction", alt, "deg");
  EXPECT_NEAR(rho.Eval(1000.0), 1.0, kTol);    // 1.10 + 0.5 (0.90 - 1.10)
  EXPECT_EQ(rho.Eval(-100.0), 1.10);           // clamped below (the original: 1.11)
  EXPECT_EQ(rho.Eval(60000.0), 0.0);           // held above 50 km
  EXPECT_NEAR(p.Eval(3500.0), 67000.0, 1e-9);  // 79000 + 0.5 (55000 - 79000)
  EXPECT_NEAR(t.Eval(25000.0), -52.25, kTol);  // -58 + 0.5 (-46.5 + 58)
  EXPECT_EQ(t.Eval(30000.0), -46.5);           // the repeated breakpoint
  EXPECT_NEAR(t.Eval(35000.0), -35.75, kTol);  // -46.5 + 0.5 (-25 + 46.5)
  EXPECT_EQ(t.Eval(200000.0), -90.0);
  EXPECT_NEAR(speed.Eval(45000.0), 35.0, kTol);  // 20 + 0.5 (50 - 20)
  EXPECT_NEAR(dir.Eval(1000.0), -35.0, kTol);    // 0 + 0.5 (-70 - 0)
  EXPECT_EQ(dir.Eval(50000.0), -90.0);
}

// Converting the reference decks again gives the shipped files byte for byte, and the loaded
// files hold exactly the deck's breakpoints and values.
void ExpectShippedFileIsTheConversion(const std::string& deck_file, cadac::DeckKind kind,
                                      const std::string& shipped) {
  const cadac::CadacTableDeck deck = cadac::ReadCadacTableDeck(deck_file);
  const std::string fresh =
      cadac::ConvertDeckToYaml(deck, kind, fs::path(deck_file).filename().string());
  const std::string file = ShippedFile(shipped);
  const std::string have = ReadText(file);
  if (fresh != have) {
    std::istringstream a(fresh), b(have);
    std::string la, lb;
    int n = 0;
    while (true) {
      ++n;
      const bool ga = static_cast<bool>(std::getline(a, la));
      const bool gb = static_cast<bool>(std::getline(b, lb));
      if (!ga && !gb) break;
      if (!ga || !gb || la != lb) {
        ADD_FAILURE() << file << " differs from a fresh conversion of " << deck_file << " at line "
                      << n << ":\n  shipped: " << (gb ? lb : "<end>")
                      << "\n  fresh:   " << (ga ? la : "<end>")
                      << "\nregenerate it (data/slv/README.md)";
        break;
      }
    }
    ADD_FAILURE() << file << " is not the conversion of " << deck_file;
  }
  const scenario::TableSet set = scenario::LoadTableFile(file);
  ASSERT_EQ(set.tables().size(), deck.tables.size());
  for (std::size_t i = 0; i < deck.tables.size(); ++i) {
    const cadac::NamedTable& d = deck.tables[i];
    const scenario::TableRecord& r = set.tables()[i];
    EXPECT_EQ(r.name, d.name);
    ASSERT_EQ(r.dimension(), d.dimension) << d.name;
    if (d.dimension == 1) {
      const auto& t = std::get<Table1D>(r.table);
      EXPECT_EQ(t.x(), d.breakpoints[0]) << d.name;
      EXPECT_EQ(t.y(), d.values) << d.name;
    } else {
      const auto& t = std::get<Table2D>(r.table);
      EXPECT_EQ(t.x1(), d.breakpoints[0]) << d.name;
      EXPECT_EQ(t.x2(), d.breakpoints[1]) << d.name;
      EXPECT_EQ(t.values(), d.values) << d.name;
    }
  }
}

TEST(ShippedTables, AeroDeckFileIsAFreshConversionOfTheReferenceDeck) {
  REQUIRE_SHARED_DECK(deck, "aero_deck_SLV.asc");
  ExpectShippedFileIsTheConversion(deck, cadac::DeckKind::kSlvAero, "aero_deck.yaml");
}

TEST(ShippedTables, WeatherFileIsAFreshConversionOfTheReferenceDeck) {
  REQUIRE_SHARED_DECK(deck, "weather_deck_Wallops.asc");
  ExpectShippedFileIsTheConversion(deck, cadac::DeckKind::kWallopsWeather, "weather_wallops.yaml");
}

// A deck read directly into its tables (DeckTableSet, what a deck's run and a scenario naming
// an .asc deck use) holds what the converted file's reading holds: names, descriptions, units,
// header, and every breakpoint and value bit for bit; only the tables' lines are the deck's.
void ExpectDeckTableSetIsTheConvertedFile(const std::string& deck_file, cadac::DeckKind kind) {
  const cadac::CadacTableDeck deck = cadac::ReadCadacTableDeck(deck_file);
  const scenario::TableSet direct = cadac::DeckTableSet(deck, kind, deck_file);
  const scenario::TableSet parsed = scenario::ParseTableFile(
      cadac::ConvertDeckToYaml(deck, kind, fs::path(deck_file).filename().string()), deck_file);
  EXPECT_EQ(direct.file(), parsed.file());
  EXPECT_EQ(direct.source_file(), parsed.source_file());
  EXPECT_EQ(direct.title(), parsed.title());
  EXPECT_EQ(direct.note(), parsed.note());
  ASSERT_EQ(direct.tables().size(), parsed.tables().size());
  const auto bits = [](const std::vector<double>& v) {
    std::vector<std::uint64_t> b(v.size());
    std::memcpy(b.data(), v.data(), v.size() * sizeof(double));
    return b;
  };
  for (std::size_t i = 0; i < parsed.tables().size(); ++i) {
    const scenario::TableRecord& d = direct.tables()[i];
    const scenario::TableRecord& p = parsed.tables()[i];
    EXPECT_EQ(d.name, p.name);
    EXPECT_EQ(d.description, p.description) << p.name;
    EXPECT_EQ(d.value_unit, p.value_unit) << p.name;
    ASSERT_EQ(d.axes.size(), p.axes.size()) << p.name;
    for (std::size_t a = 0; a < p.axes.size(); ++a) {
      EXPECT_EQ(d.axes[a].name, p.axes[a].name) << p.name;
      EXPECT_EQ(d.axes[a].unit, p.axes[a].unit) << p.name;
    }
    EXPECT_EQ(d.line, deck.tables[i].line) << p.name;
    ASSERT_EQ(d.table.index(), p.table.index()) << p.name;
    if (const auto* t = std::get_if<Table1D>(&p.table)) {
      const auto& u = std::get<Table1D>(d.table);
      EXPECT_EQ(bits(u.x()), bits(t->x())) << p.name;
      EXPECT_EQ(bits(u.y()), bits(t->y())) << p.name;
    } else {
      const auto& t2 = std::get<Table2D>(p.table);
      const auto& u = std::get<Table2D>(d.table);
      EXPECT_EQ(bits(u.x1()), bits(t2.x1())) << p.name;
      EXPECT_EQ(bits(u.x2()), bits(t2.x2())) << p.name;
      EXPECT_EQ(bits(u.values()), bits(t2.values())) << p.name;
    }
  }
}

TEST(DeckTables, AeroDeckReadDirectlyIsTheConvertedFile) {
  REQUIRE_SHARED_DECK(deck, "aero_deck_SLV.asc");
  ExpectDeckTableSetIsTheConvertedFile(deck, cadac::DeckKind::kSlvAero);
}

TEST(DeckTables, WeatherDeckReadDirectlyIsTheConvertedFile) {
  REQUIRE_SHARED_DECK(deck, "weather_deck_Wallops.asc");
  ExpectDeckTableSetIsTheConvertedFile(deck, cadac::DeckKind::kWallopsWeather);
}

TEST(DeckTables, DirectReadingRejectsWhatTheConversionRejects) {
  const cadac::CadacTableDeck wrong_dim =
      cadac::ParseCadacTableDeck("TITLE x\n\n2DIM speed\nNX1 1 NX2 2\n0 0 1 2\n  1\n", "w.asc");
  EXPECT_EQ(InputErrorOf(
                [&] { cadac::DeckTableSet(wrong_dim, cadac::DeckKind::kWallopsWeather, "w.asc"); }),
            "w.asc:3: speed: is a 2DIM table, expected 1DIM in the weather deck");
}

// ---------------------------------------------------------------------------------------------
// Converter.

using ConvertDeck = TempDir;

TEST_F(ConvertDeck, WritesAFileThatLoadsBackAndLeavesNoTemporaryFile) {
  REQUIRE_SHARED_DECK(deck, "weather_deck_Wallops.asc");
  const std::string out = (dir_ / "w.yaml").string();
  Write("w.yaml", "old content");
  EXPECT_EQ(cadac::ConvertDeckFile(cadac::DeckKind::kWallopsWeather, deck, out), 5u);
  EXPECT_EQ(ReadText(out), ReadText(ShippedFile("weather_wallops.yaml")));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(ConvertDeck, RejectsTheWrongKindOfDeck) {
  REQUIRE_SHARED_DECK(weather, "weather_deck_Wallops.asc");
  const std::string out = (dir_ / "a.yaml").string();
  EXPECT_EQ(InputErrorOf([&] { cadac::ConvertDeckFile(cadac::DeckKind::kSlvAero, weather, out); }),
            weather +
                ":5: density: not a table of the SLV aero deck (rocket6 convert-aero-deck "
                "converts ca0slvN_vs_mach, caaslvN_vs_mach, ca0bslvN_vs_mach, "
                "cn0slvN_vs_mach_alpha, clm0slvN_vs_mach_alpha and clmqslvN_vs_mach for N = "
                "3, 2, 1)");
  EXPECT_FALSE(fs::exists(out));
}

TEST(ConvertDeckText, RejectsMissingTablesAndWrongDimensions) {
  const cadac::CadacTableDeck partial =
      cadac::ParseCadacTableDeck("1DIM density\nNX1 1\n0 1.2\n", "w.asc");
  EXPECT_EQ(InputErrorOf([&] {
              cadac::ConvertDeckToYaml(partial, cadac::DeckKind::kWallopsWeather, "w.asc");
            }),
            "w.asc: pressure: missing table 'pressure' of the weather deck (rocket6 "
            "convert-weather-deck needs all of density, pressure, temperature, speed and "
            "direction)");
  const cadac::CadacTableDeck wrong_dim =
      cadac::ParseCadacTableDeck("TITLE x\n\n2DIM speed\nNX1 1 NX2 2\n0 0 1 2\n  1\n", "w.asc");
  EXPECT_EQ(InputErrorOf([&] {
              cadac::ConvertDeckToYaml(wrong_dim, cadac::DeckKind::kWallopsWeather, "w.asc");
            }),
            "w.asc:3: speed: is a 2DIM table, expected 1DIM in the weather deck");
}

TEST_F(ConvertDeck, AtomicWriteNeedsAnExistingDirectory) {
  const std::string out = (dir_ / "missing" / "x.yaml").string();
  EXPECT_EQ(InputErrorOf([&] { config::WriteFileAtomically(out, "x"); }),
            out + ": output directory " + (dir_ / "missing").string() + " does not exist");
  // A failing check leaves the old file as it was and no temporary file.
  const std::string kept = Write("kept.yaml", "old");
  EXPECT_THROW(config::WriteFileAtomically(
                   kept, "new", [](const std::string&) { throw std::runtime_error("no"); }),
               std::runtime_error);
  EXPECT_EQ(ReadText(kept), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

// ---------------------------------------------------------------------------------------------
// Table file loader.

const char* kGoodTableFile = R"(format: rocket6-tables-v1
header:
  source_file: hand.asc
tables:
  - name: cube
    value_unit: "-"
    axes:
      - {name: x_m, unit: m, breakpoints: [0, 1]}
      - {name: y_m, unit: m, breakpoints: [0, 1]}
      - {name: z_m, unit: m, breakpoints: [0, 1]}
    values:
      - [[0, 4], [2, 6]]
      - [[1, 5], [3, 7]]
  - name: line
    description: a line
    value_unit: m/s
    axes:
      - name: alt_m
        unit: m
        breakpoints: [0, 10, 10, 20]
    values: [0, 1, 5, 7]
)";

// kGoodTableFile with its numbers written as text (scenario/table_files.hpp): a literal block
// of rows for the 3-D table, one-line text for the 1-D table and all breakpoints.
const char* kGoodTableFileAsText = R"(format: rocket6-tables-v1
header:
  source_file: hand.asc
tables:
  - name: cube
    value_unit: "-"
    axes:
      - {name: x_m, unit: m, breakpoints: 0 1}
      - {name: y_m, unit: m, breakpoints: "0 1"}
      - {name: z_m, unit: m, breakpoints: [0, 1]}
    values: |   # one line per (x, y)
      0 4       # x 0, y 0
      2 6

      1   5     # x 1, y 0
      3 7
  - name: line
    description: a line
    value_unit: m/s
    axes:
      - name: alt_m
        unit: m
        breakpoints: 0 10 10 20
    values: 0 1 5 7   # a comment
)";

using TableFile = TempDir;

TEST_F(TableFile, NumbersAsTextAreTheNumbersOfLists) {
  const scenario::TableSet a = scenario::LoadTableFile(Write("lists.yaml", kGoodTableFile));
  const scenario::TableSet b = scenario::LoadTableFile(Write("text.yaml", kGoodTableFileAsText));
  const scenario::AxisSpec x{"x_m", "m"}, y{"y_m", "m"}, z{"z_m", "m"};
  const Table3D& ca = a.Require3D("cube", x, y, z, "-");
  const Table3D& cb = b.Require3D("cube", x, y, z, "-");
  EXPECT_EQ(ca.x1(), cb.x1());
  EXPECT_EQ(ca.x2(), cb.x2());
  EXPECT_EQ(ca.x3(), cb.x3());
  EXPECT_EQ(ca.values(), cb.values());
  EXPECT_EQ(cb.values(), (std::vector<double>{0, 4, 2, 6, 1, 5, 3, 7}));
  const Table1D& la = a.Require1D("line", {"alt_m", "m"}, "m/s");
  const Table1D& lb = b.Require1D("line", {"alt_m", "m"}, "m/s");
  EXPECT_EQ(la.x(), lb.x());
  EXPECT_EQ(la.y(), lb.y());
}

TEST_F(TableFile, LoadsOneTwoAndThreeDimensionalTables) {
  const scenario::TableSet set = scenario::LoadTableFile(Write("t.yaml", kGoodTableFile));
  EXPECT_EQ(set.source_file(), "hand.asc");
  EXPECT_EQ(set.title(), "");
  const Table3D& cube = set.Require3D("cube", {"x_m", "m"}, {"y_m", "m"}, {"z_m", "m"}, "-");
  EXPECT_NEAR(cube.Eval(0.5, 0.25, 0.75), 4.0, kTol);
  EXPECT_EQ(cube.Eval(1, 0, 0), 1.0);
  const Table1D& line = set.Require1D("line", {"alt_m", "m"}, "m/s");
  EXPECT_EQ(line.Eval(10.0), 5.0);
  EXPECT_EQ(set.Find("line")->description, "a line");
  EXPECT_EQ(set.Find("line")->line, 14);
}

TEST_F(TableFile, RequireNamesWhatIsMissingOrDifferent) {
  const std::string file = Write("t.yaml", kGoodTableFile);
  const scenario::TableSet set = scenario::LoadTableFile(file);
  EXPECT_EQ(InputErrorOf([&] {
              set.Require1D("lines", {"alt_m", "m"}, "m/s");
            }),
            file +
                ": tables.lines: missing required table 'lines' (did you mean 'line'?); the "
                "file has 2 tables");
  EXPECT_EQ(InputErrorOf([&] {
              set.Require1D("line", {"alt_m", "m"}, "Pa");
            }),
            file +
                ":14:5: tables.line: expected a 1-D table of values in [Pa] vs (alt_m [m]), "
                "found a 1-D table of values in [m/s] vs (alt_m [m])");
  EXPECT_EQ(InputErrorOf([&] {
              set.Require2D("line", {"alt_m", "m"}, {"mach", "-"}, "m/s");
            }),
            file +
                ":14:5: tables.line: expected a 2-D table of values in [m/s] vs (alt_m [m], "
                "mach [-]), found a 1-D table of values in [m/s] vs (alt_m [m])");
}

struct BadTableFile {
  const char* what;
  const char* from;  // replaced in kGoodTableFile by...
  const char* to;
  const char* message;  // ...and the message after "<file>:"
};

void PrintTo(const BadTableFile& b, std::ostream* os) { *os << b.what; }

class TableFileRejects : public TempDir, public ::testing::WithParamInterface<BadTableFile> {};

TEST_P(TableFileRejects, WithLineColumnAndKey) {
  const BadTableFile& bad = GetParam();
  std::string text = kGoodTableFile;
  const auto at = text.find(bad.from);
  ASSERT_NE(at, std::string::npos) << bad.what;
  text.replace(at, std::string(bad.from).size(), bad.to);
  const std::string file = Write("bad.yaml", text);
  const std::string message = InputErrorOf([&] { scenario::LoadTableFile(file); });
  ASSERT_FALSE(message.empty()) << bad.what << ": accepted";
  const std::string expected = file + ":" + bad.message;
  EXPECT_EQ(message.substr(0, expected.size()), expected) << bad.what << ": got\n  " << message;
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, TableFileRejects,
    ::testing::Values(
        BadTableFile{"misspelled key", "format:", "formt:",
                     "1:1: formt: unknown key 'formt' (did you mean 'format'?)"},
        BadTableFile{"wrong format", "rocket6-tables-v1", "rocket6-tables-v2",
                     "1:9: format: expected 'rocket6-tables-v1', got 'rocket6-tables-v2'"},
        BadTableFile{"unknown unit", "value_unit: m/s", "value_unit: mps",
                     "16:17: tables.line.value_unit: unknown unit 'mps'; known units: -, deg"},
        BadTableFile{"not a number", "[0, 10, 10, 20]", "[0, ten, 10, 20]",
                     "20:26: tables.line.axes[0].breakpoints[1]: expected a finite number, got "
                     "'ten'"},
        BadTableFile{"descending breakpoints", "[0, 10, 10, 20]", "[0, 10, 5, 20]",
                     "20:30: tables.line.axes[0].breakpoints[2]: breakpoints must be ascending, "
                     "but 5 follows 10"},
        BadTableFile{"wrong row length", "[0, 1, 5, 7]", "[0, 1, 5]",
                     "21:13: tables.line.values: expected 4 numbers, one per alt_m breakpoint, "
                     "got 3"},
        BadTableFile{"wrong 3-D shape", "[[1, 5], [3, 7]]", "[[1, 5], [3]]",
                     "13:18: tables.cube.values[1][1]: expected 2 numbers, one per z_m "
                     "breakpoint, got 1"},
        BadTableFile{"missing rows", "      - [[1, 5], [3, 7]]\n", "",
                     "12:7: tables.cube.values: expected a list of 2 rows, one per x_m "
                     "breakpoint, got a list of 1"},
        BadTableFile{"duplicate table", "name: line", "name: cube",
                     "14:11: tables[1].name: duplicate table 'cube' (first at line 5)"},
        BadTableFile{"missing value unit", "    value_unit: \"-\"\n", "",
                     "5:5: tables.cube.value_unit: missing required key 'value_unit'"},
        BadTableFile{"unknown axis key", "{name: y_m,", "{nmae: y_m,",
                     "9:10: tables.cube.axes[1].nmae: unknown key 'nmae' (did you mean "
                     "'name'?)"},
        BadTableFile{"too many axes", "      - {name: z_m, unit: m, breakpoints: [0, 1]}\n",
                     "      - {name: z_m, unit: m, breakpoints: [0, 1]}\n      - {name: w, "
                     "unit: m, breakpoints: [0]}\n",
                     "8:7: tables.cube.axes: expected a list of 1 to 3 axes, got a list of 4"},
        BadTableFile{"infinite value", "[0, 1, 5, 7]", "[0, 1, .inf, 7]",
                     "21:20: tables.line.values[2]: expected a finite number, got '.inf'"},
        BadTableFile{"YAML syntax", "[0, 1, 5, 7]", "[0, 1, 5, 7",
                     "22:1: YAML syntax error: end of sequence flow not found"},
        // Numbers as text: each number located in the file.
        BadTableFile{"not a number in text", "breakpoints: [0, 10, 10, 20]",
                     "breakpoints: 0 10 1O 20",
                     "20:27: tables.line.axes[0].breakpoints: expected a finite number, got "
                     "'1O'"},
        BadTableFile{"descending breakpoints in text", "breakpoints: [0, 10, 10, 20]",
                     "breakpoints: 0 10 5 20",
                     "20:27: tables.line.axes[0].breakpoints: breakpoints must be ascending, "
                     "but 5 follows 10"},
        BadTableFile{"wrong count in text", "values: [0, 1, 5, 7]", "values: 0 1 5",
                     "21:13: tables.line.values: expected 4 numbers, one per alt_m breakpoint, "
                     "got 3"},
        BadTableFile{"bad number in a block", "    values:\n      - [[0, 4], [2, 6]]\n",
                     "    values: |\n      0 4\n      2 6x\n",
                     "13:9: tables.cube.values: expected a finite number, got '6x'"},
        BadTableFile{"short line in a block",
                     "    values:\n      - [[0, 4], [2, 6]]\n      - [[1, 5], [3, 7]]\n",
                     "    values: |\n      0 4\n      2\n      1 5\n      3 7\n",
                     "13:7: tables.cube.values: expected 2 numbers in each line, one per z_m "
                     "breakpoint, got 1"},
        BadTableFile{"missing lines in a block",
                     "    values:\n      - [[0, 4], [2, 6]]\n      - [[1, 5], [3, 7]]\n",
                     "    values: |\n      0 4\n      2 6\n      1 5\n",
                     "11:13: tables.cube.values: expected 4 lines of values, one per x_m and "
                     "y_m breakpoint pair, got 3"},
        BadTableFile{"rows folded onto one line",
                     "    values:\n      - [[0, 4], [2, 6]]\n      - [[1, 5], [3, 7]]\n",
                     "    values: >\n      0 4\n      2 6\n      1 5\n      3 7\n",
                     "11:13: tables.cube.values: expected 2 numbers in each line, one per z_m "
                     "breakpoint, got 8 (lines of values need a literal block: values: |)"}),
    [](const ::testing::TestParamInfo<BadTableFile>& info) {
      std::string name = info.param.what;
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST_F(TableFile, RefusesTooManyValuesBeforeAllocating) {
  // 100000 x 101 breakpoints: more values than a table may have (the file cannot hold them).
  const auto axis = [](int n) {
    std::string bp = "[0";
    for (int i = 1; i < n; ++i) bp += fmt::format(", {}", i);
    return bp + "]";
  };
  const std::string file = Write("big.yaml", fmt::format(R"(format: rocket6-tables-v1
header: {{source_file: x}}
tables:
  - name: big
    value_unit: "-"
    axes:
      - {{name: a, unit: "-", breakpoints: {}}}
      - {{name: b, unit: "-", breakpoints: {}}}
    values: []
)",
                                                         axis(100000), axis(101)));
  EXPECT_EQ(InputErrorOf([&] { scenario::LoadTableFile(file); }),
            file +
                ":7:7: tables.big.axes: 10100000 values are too many: at most 10000000 per "
                "table");
}

TEST(TableFileMissing, IsAnInputError) {
  EXPECT_EQ(InputErrorOf([] { scenario::LoadTableFile("/nonexistent/t.yaml"); }),
            "/nonexistent/t.yaml: table file not found");
}

}  // namespace
}  // namespace rocket6
