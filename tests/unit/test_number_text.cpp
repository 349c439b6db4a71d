// output::WriteG12 against std::to_chars(general, 12), which is printf's %.12g: byte for byte
// on the numbers where the fast path could go wrong (powers of ten and their neighbours, the
// exact ties and the near ties of 13-digit decimals, the ends of its range) and on random ones.

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "output/number_text.hpp"

namespace rocket6 {
namespace {

std::string Reference(double v) {
  char buf[32];
  return {buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12).ptr};
}

std::string Fast(double v) {
  char buf[32];
  return {buf, output::WriteG12(buf, v)};
}

// Counts the values checked; fails at the first few that differ.
int ExpectSameText(const std::vector<double>& values) {
  int failures = 0;
  for (const double v : values) {
    for (const double s : {v, -v}) {
      const std::string want = Reference(s), got = Fast(s);
      if (want != got && ++failures <= 5) {
        ADD_FAILURE() << "WriteG12(" << std::hexfloat << s << ") = " << got << ", %.12g gives "
                      << want;
      }
    }
  }
  return failures;
}

double FromText(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST(NumberText, PowersOfTenTheirNeighboursAndTheRangeEnds) {
  std::vector<double> v = {0.0,
                           std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::min(),
                           std::numeric_limits<double>::denorm_min(),
                           1e-15,
                           1e38,
                           0.5,
                           1.5,
                           2.5,
                           0.1,
                           0.2,
                           0.3,
                           1.0 / 3.0,
                           2.0 / 3.0,
                           6378137.0,
                           -120.49,
                           9.80665};
  for (int e = -20; e <= 45; ++e) {
    const double p = FromText("1e" + std::to_string(e));
    double up = p, down = p;
    v.push_back(p);
    for (int i = 0; i < 4; ++i) {
      up = std::nextafter(up, HUGE_VAL);
      down = std::nextafter(down, 0.0);
      v.push_back(up);
      v.push_back(down);
    }
    // Just below and at the carry into the next power: 9.99999999999(5)e(e-1).
    for (const char* m :
         {"9.999999999995", "9.9999999999949", "9.9999999999951", "9.99999999999"}) {
      v.push_back(FromText(std::string(m) + "e" + std::to_string(e - 1)));
    }
  }
  EXPECT_EQ(ExpectSameText(v), 0);
}

TEST(NumberText, ExactAndNearTiesOfThirteenDigitDecimals) {
  // Integers with 13 digits ending in 5 are exact ties (round half to even); decimals with 13
  // digits ending in 5 are near ties, on either side, by their binary rounding.
  std::mt19937_64 rng(20261225);
  std::uniform_int_distribution<std::int64_t> mantissa(100000000000, 999999999999);
  std::uniform_int_distribution<int> exponent(-18, 40);
  std::vector<double> v;
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t m = mantissa(rng);
    v.push_back(FromText(std::to_string(m) + "5e" + std::to_string(exponent(rng))));
    v.push_back(FromText(std::to_string(m) + "4999999e" + std::to_string(exponent(rng))));
    v.push_back(FromText(std::to_string(m) + "5000001e" + std::to_string(exponent(rng))));
  }
  for (std::int64_t m = 1000000000005; m < 1000000000005 + 2000; m += 10) {
    v.push_back(static_cast<double>(m));
    v.push_back(static_cast<double>(m) / 8.0);  // exact binary fractions: ties below 1e12 too
  }
  EXPECT_EQ(ExpectSameText(v), 0);
}

TEST(NumberText, RandomBitPatternsAndMagnitudes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> log10_of(-20.0, 40.0);
  std::vector<double> v;
  for (int i = 0; i < 500000; ++i) {
    std::uint64_t bits = rng();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    v.push_back(std::fabs(d));
    v.push_back(std::pow(10.0, log10_of(rng)));
  }
  EXPECT_EQ(ExpectSameText(v), 0);
}

}  // namespace
}  // namespace rocket6
