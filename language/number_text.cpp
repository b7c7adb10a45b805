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

}  // namespace

void append_fixed(std::string& out, double value, int decimals) {
  static constexpr double scales[] = {1.0, 10.0, 100.0, 1000.0};
  if (decimals >= 0 && decimals <= 3 && std::abs(value) < 1e9) {
    // |value| · 10^N is within 10^-6 of the exact product below 10^12; a product more than 10^-4
    // from a half rounds to the nearest whole number as the exact one does.
    const double scaled = std::abs(value) * scales[decimals];
    const double whole = std::nearbyint(scaled);
    if (std::abs(scaled - whole) < 0.5 - 1e-4) {
      char digits[32];
      char* at = digits;
      if (std::signbit(value)) *at++ = '-';
      const auto n = static_cast<std::uint64_t>(whole);
      const auto scale = static_cast<std::uint64_t>(scales[decimals]);
      at = std::to_chars(at, digits + sizeof digits, n / scale).ptr;
      if (decimals > 0) {
        *at++ = '.';
        std::uint64_t fraction = n % scale;
        for (int d = decimals - 1; d >= 0; --d) {
          at[d] = static_cast<char>('0' + fraction % 10);
          fraction /= 10;
        }
        at += decimals;
      }
      out.append(digits, at);
      return;
    }
  }
  fmt::format_to(std::back_inserter(out), "{:.{}f}", value, decimals);
}

void append_general(std::string& out, double value, int precision) {
  const double magnitude = std::abs(value);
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
