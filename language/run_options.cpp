#include "language/run_options.hpp"

#include <fmt/format.h>

namespace slp {

std::string RunOptions::describe_weighting() const {
  std::string text(to_string(weighting));
  if (weighting == Weighting::adaptive && estimator != Estimator::filter) {
    text += fmt::format(" ({} estimator)", to_string(estimator));
  }
  return text;
}

}  // namespace slp
