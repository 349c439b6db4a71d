#include "output/number_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace rocket6::output {
namespace {

// The scaling below needs the x87 format's 64-bit significand (10^27 exact, and a rounding
// error far below the half unit of the 12-digit integer) and reads its bytes; where long
// double is another format, std::to_chars writes every number.
constexpr bool kExtendedPrecision =
    std::numeric_limits<long double>::digits == 64 && sizeof(long double) >= 10;

constexpr int kMaxPow = 27;  // 5^27 < 2^64: 10^0 ... 10^27 are exact

struct Pow10Table {
  long double p[kMaxPow + 1];
  constexpr Pow10Table() : p() {
    long double x = 1.0L;
    for (int i = 0; i <= kMaxPow; ++i, x *= 10.0L) p[i] = x;  // every product exact
  }
};
constexpr Pow10Table kPow10;

constexpr std::uint64_t kLow = 100000000000;    // 10^11: the smallest 12-digit integer
constexpr std::uint64_t kHigh = 1000000000000;  // 10^12

// "00" "01" ... "99".
constexpr char kTwoDigits[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Whether long double arithmetic has its 64 bits where this runs: valgrind, for one, computes
// it in double precision, and there every number goes to std::to_chars.
bool ExtendedArithmetic() {
  static const bool kOk = [] {
    volatile long double one = 1.0L, tiny = 0x1p-60L;
    return (one + tiny) - one == tiny;
  }();
  return kOk;
}

char* Fallback(char* out, double v) {
  return std::to_chars(out, out + 24, v, std::chars_format::general, 12).ptr;
}

// a 10^q, q in [-kMaxPow, kMaxPow], with one rounding.
long double Scaled(double a, int q) { return q >= 0 ? a * kPow10.p[q] : a / kPow10.p[-q]; }

}  // namespace

char* WriteG12(char* out, double v) {
  if (v == 0.0) {  // half a trajectory's numbers (winds, gusts, an ideal navigation's errors)
    if (std::signbit(v)) *out++ = '-';
    *out++ = '0';
    return out;
  }
  if constexpr (!kExtendedPrecision) return Fallback(out, v);
  if (!ExtendedArithmetic()) return Fallback(out, v);
  const double a = std::fabs(v);
  // NaN, the infinities, and the magnitudes outside the exact powers' reach.
  if (!(a >= 1e-15 && a < 1e38)) return Fallback(out, v);
  std::uint64_t bits;
  std::memcpy(&bits, &a, sizeof bits);
  const int e2 = static_cast<int>(bits >> 52) - 1023;  // floor(log2 a): a is normal here
  // floor(e2 log10 2) (78913 / 2^18 = log10 2 to 6e-7, exact for |e2| < 1650): 10^k <= a, and
  // k is floor(log10 a) or one less.
  int k = (e2 * 78913) >> 18;
  long double p = Scaled(a, 11 - k);  // in [10^11, 10^13)
  if (p >= static_cast<long double>(kHigh)) p = Scaled(a, 11 - ++k);
  // p < 10^12 < 2^40: its rounding error is at most 2^-25. Only within that of a tie can the
  // exact value's rounding differ from p's; std::to_chars decides those (and exact ties).
  // p rounded to the nearest integer by adding 2^63: the sum's 64-bit significand (the x87
  // format's first 8 bytes, its integer bit explicit) is that integer plus 2^63. A conversion
  // to an integer would switch the x87 rounding mode there and back.
  const long double r = p + 0x1p63L;
  std::uint64_t significand;
  std::memcpy(&significand, &r, sizeof significand);
  std::uint64_t n = significand - (std::uint64_t{1} << 63);
  const long double frac = p - static_cast<long double>(static_cast<std::int64_t>(n));  // exact
  if (0.5L - std::fabs(frac) <= 0x1p-23L) return Fallback(out, v);
  if (n == kHigh) {  // 999999999999.5 and up: one more digit before the point
    n = kLow;
    ++k;
  }
  if (n < kLow || n >= kHigh) return Fallback(out, v);  // not reached; a guard

  // The 12 digits, two at a time from two independent halves of six.
  char d[12];
  std::uint32_t halves[2] = {static_cast<std::uint32_t>(n / 1000000),
                             static_cast<std::uint32_t>(n % 1000000)};
  for (int h = 0; h < 2; ++h) {
    std::uint32_t x = halves[h];
    for (int i = 4; i >= 0; i -= 2) {
      std::memcpy(d + 6 * h + i, kTwoDigits + 2 * (x % 100), 2);
      x /= 100;
    }
  }
  int last = 11;  // the last significant digit: trailing zeros are dropped
  while (last > 0 && d[last] == '0') --last;

  if (v < 0.0) *out++ = '-';
  if (k >= -4 && k < 12) {
    // Fixed notation with 11 - k decimals, trailing zeros dropped.
    if (k >= 0) {
      std::memcpy(out, d, static_cast<std::size_t>(k) + 1);
      out += k + 1;
      if (last > k) {
        *out++ = '.';
        std::memcpy(out, d + k + 1, static_cast<std::size_t>(last - k));
        out += last - k;
      }
    } else {
      *out++ = '0';
      *out++ = '.';
      for (int z = 0; z < -k - 1; ++z) *out++ = '0';
      std::memcpy(out, d, static_cast<std::size_t>(last) + 1);
      out += last + 1;
    }
    return out;
  }
  // Scientific: d.ddd...e+XX, the exponent of at least two digits (here at most two).
  *out++ = d[0];
  if (last > 0) {
    *out++ = '.';
    std::memcpy(out, d + 1, static_cast<std::size_t>(last));
    out += last;
  }
  *out++ = 'e';
  *out++ = k < 0 ? '-' : '+';
  const int x = k < 0 ? -k : k;
  *out++ = static_cast<char>('0' + x / 10);
  *out++ = static_cast<char>('0' + x % 10);
  return out;
}

}  // namespace rocket6::output
