#pragma once
// Numbers appended to a text as fmt writes them, without fmt's parsing of a format string per
// number on the common path: the report page's coordinates and the events' words for people are
// tens of thousands of numbers a run (docs/performance.md, *The events and the report page*).
// Every function gives the bytes fmt gives; fmt itself writes the rare value near a tie.

#include <string>

namespace slp {

// `value` as fmt's "{:.Nf}", N = `decimals` (0 to 3): correctly rounded, ties to even, "-0.0" for
// a small negative.
void append_fixed(std::string& out, double value, int decimals);

// `value` as fmt's "{:.Ng}", N = `precision` (1 to 9): N significant digits, trailing zeros
// dropped, an exponent (`1.5e-05`, `2e+06`) below 1e-4 and from 10^N.
void append_general(std::string& out, double value, int precision);

// A whole number, in decimal.
void append_integer(std::string& out, long long value);

}  // namespace slp
