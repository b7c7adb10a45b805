#include "language/number_text.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace slp {

namespace {

constexpr double powers_of_ten[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13};

// The whole number nearest to `scaled` (a product |value| · 10^k below 10^13, within 10^-3 of the
// exact product), if the exact product rounds to it as surely: more than 10^-4 from a half.
bool surely_rounded(double scaled, std::uint64_t& whole) {
  const double nearest = std::nearbyint(scaled);
  if (!(std::abs(scaled - nearest) < 0.5 - 1e-4)) return false;
  whole = static_cast<std::uint64_t>(nearest);
  return true;
}

// `n` as `digits` digits, zeros in front, at `at`; returns the end.
char* put_digits(char* at, std::uint64_t n, int digits) {
  for (int d = digits - 1; d >= 0; --d) {
    at[d] = static_cast<char>('0' + n % 10);
    n /= 10;
  }
  return at + digits;
}

// `n` in decimal, its last digit before `end`; returns where its first is.
char* put_whole(char* end, std::uint64_t n) {
  static constexpr char pairs[] =
      "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
      "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
      "8081828384858687888990919293949596979899";
  while (n >= 100) {
    const std::uint64_t two = n % 100;
    n /= 100;
    *--end = pairs[2 * two + 1];
    *--end = pairs[2 * two];
  }
  if (n >= 10) {
    *--end = pairs[2 * n + 1];
    *--end = pairs[2 * n];
  } else {
    *--end = static_cast<char>('0' + n);
  }
  return end;
}

// The last `decimals` digits of `n` and the point before them, before `end`.
template <int decimals>
char* put_decimals(char* end, std::uint64_t n) {
  for (int d = 0; d < decimals; ++d) {
    *--end = static_cast<char>('0' + n % 10);
    n /= 10;
  }
  *--end = '.';
  return end;
}

}  // namespace

void append_fixed(std::string& out, double value, int decimals) {
  static constexpr std::uint64_t scales[] = {1, 10, 100, 1000};
  if (decimals >= 0 && decimals <= 3 && std::abs(value) < 1e9) {
    // |value| · 10^N is within 10^-6 of the exact product below 10^12; a product more than 10^-4
    // from a half rounds to the nearest whole number as the exact one does. Its whole part and
    // fraction are exact (no libm call, no rounding mode asked).
    const double scaled = std::abs(value) * static_cast<double>(scales[decimals]);
    auto n = static_cast<std::uint64_t>(scaled);
    const double fraction = scaled - static_cast<double>(n);
    if (fraction > 0.5 + 1e-4) ++n;
    if (fraction > 0.5 + 1e-4 || fraction < 0.5 - 1e-4) {
      // The decimals from the last, the point, the whole part two digits at a time, the sign.
      char text[32];
      char* const end = text + sizeof text;
      char* at = end;
      // The divisions by constants (multiplications), one case a number of decimals.
      switch (decimals) {
        case 1:
          *--at = static_cast<char>('0' + n % 10);
          *--at = '.';
          n /= 10;
          break;
        case 2:
          at = put_decimals<2>(at, n);
          n /= 100;
          break;
        case 3:
          at = put_decimals<3>(at, n);
          n /= 1000;
          break;
        default:
          break;
      }
      at = put_whole(at, n);
      if (std::signbit(value)) *--at = '-';
      out.append(at, static_cast<std::size_t>(end - at));
      return;
    }
  }
  fmt::format_to(std::back_inserter(out), "{:.{}f}", value, decimals);
}

void append_general(std::string& out, double value, int precision) {
  const double magnitude = std::abs(value);
  if (magnitude == 0.0) {  // a pose's components are mostly 0
    out += std::signbit(value) ? "-0" : "0";
    return;
  }
  if (precision >= 1 && precision <= 9 && magnitude >= 1e-4 && magnitude < 1e9) {
    // The decimal exponent of the value rounded to `precision` digits: the value's own, or one
    // more where it rounds up to a power of ten (999.9996 to 1000.00).
    int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    if (exponent >= -5 && exponent <= 9) {
      if (exponent < -4) exponent = -4;  // log10 a hair below an exact power of ten
      std::uint64_t whole = 0;
      int shift = precision - 1 - exponent;  // digits after the point
      const auto scaled = [&] {
        return shift >= 0 ? magnitude * powers_of_ten[shift] : magnitude / powers_of_ten[-shift];
      };
      bool sure = shift >= -9 && shift <= 13 && surely_rounded(scaled(), whole);
      const auto limit = static_cast<std::uint64_t>(powers_of_ten[precision]);
      if (sure && whole >= limit) {  // rounded up to 10^precision: one exponent more
        ++exponent;
        --shift;
        sure = shift >= -9 && shift <= 13 && surely_rounded(scaled(), whole);
      } else if (sure && whole < limit / 10) {  // log10 rounded up across a power of ten
        --exponent;
        ++shift;
        sure = shift >= -9 && shift <= 13 && surely_rounded(scaled(), whole);
      }
      // Fixed notation when -4 <= exponent < precision (as %g); the exponent form is left to fmt.
      if (sure && whole < limit && whole >= limit / 10 && exponent >= -4 && exponent < precision) {
        char text[48];
        char* at = text;
        if (std::signbit(value)) *at++ = '-';
        if (shift <= 0) {
          at = std::to_chars(at, text + sizeof text, whole).ptr;
        } else {
          // Trailing zeros of the fraction are dropped, and the point with them.
          const auto scale = static_cast<std::uint64_t>(powers_of_ten[shift]);
          std::uint64_t fraction = whole % scale;
          int digits = shift;
          while (digits > 0 && fraction % 10 == 0) fraction /= 10, --digits;
          at = std::to_chars(at, text + sizeof text, whole / scale).ptr;
          if (digits > 0) {
            *at++ = '.';
            at = put_digits(at, fraction, digits);
          }
        }
        out.append(text, at);
        return;
      }
    }
  }
  fmt::format_to(std::back_inserter(out), "{:.{}g}", value, precision);
}

void append_integer(std::string& out, long long value) {
  char digits[24];
  const auto end = std::to_chars(digits, digits + sizeof digits, value).ptr;
  out.append(digits, end);
}

}  // namespace slp
