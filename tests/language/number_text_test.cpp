// Numbers appended to a text as fmt writes them (language/number_text.hpp): every value of a seeded
// scramble of magnitudes, every tie, the edges, against fmt itself.

#include "language/number_text.hpp"

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace slp {

namespace {

std::vector<double> awkward_values() {
  std::vector<double> values = {0.0,
                                -0.0,
                                0.25,
                                0.75,
                                1.25,
                                2.5,
                                -0.05,
                                -0.04,
                                0.05,
                                0.15,
                                123.45,
                                1e9 - 0.05,
                                1e9,
                                1e12 + 0.25,
                                1e300,
                                -7.0,
                                0.0005,
                                0.0015,
                                99.95,
                                1e-4,
                                9.99995e-5,
                                0.000999999,
                                999999.5,
                                999999.4,
                                999.9996,
                                99999.95,
                                450.874,
                                1e-300,
                                5e-324,
                                std::numeric_limits<double>::quiet_NaN(),
                                std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  for (int k = -400; k <= 400; ++k) values.push_back(k / 40.0);  // every tie of 1, 2 and 3 decimals
  for (int e = -6; e <= 10; ++e) {                               // powers of ten and their neighbours
    const double p = std::pow(10.0, e);
    values.insert(values.end(), {p, std::nextafter(p, 0.0), std::nextafter(p, 1e300), -p, p * 0.99999951,
                                 p * 0.9999995, p * 0.99999949});
  }
  std::uint64_t bits = 0x9e3779b97f4a7c15;  // a seeded scramble of magnitudes
  for (int i = 0; i < 3000; ++i) {
    bits = bits * 6364136223846793005 + 1442695040888963407;
    const double unit = static_cast<double>(bits >> 11) / 9007199254740992.0;
    values.push_back((unit - 0.5) * std::pow(10.0, i % 16 - 6));
  }
  return values;
}

}  // namespace

TEST_CASE("fixed decimals are written as fmt's {:.Nf}: rounded, ties to even, -0.0") {
  for (const double v : awkward_values()) {
    for (int decimals = 0; decimals <= 3; ++decimals) {
      std::string out = "x";
      append_fixed(out, v, decimals);
      std::string expected = "x";
      expected += fmt::format("{:.{}f}", v, decimals);
      INFO(fmt::format("{} to {} decimals", v, decimals));
      CHECK(out == expected);
    }
  }
}

TEST_CASE("significant digits are written as fmt's {:.Ng}: zeros dropped, an exponent outside 1e-4 to 10^N") {
  for (const double v : awkward_values()) {
    for (int precision = 1; precision <= 9; ++precision) {
      std::string out = "x";
      append_general(out, v, precision);
      std::string expected = "x";
      expected += fmt::format("{:.{}g}", v, precision);
      INFO(fmt::format("{} to {} digits", v, precision));
      CHECK(out == expected);
    }
  }
}

TEST_CASE("whole numbers are written in decimal") {
  std::string out;
  append_integer(out, 0);
  out += ' ';
  append_integer(out, -1234567890123);
  out += ' ';
  append_integer(out, std::numeric_limits<long long>::min());
  CHECK(out == "0 -1234567890123 -9223372036854775808");
}

}  // namespace slp
