#pragma once
// An error found while a program runs (language.md, *Errors*: a runtime error points at the
// statement or expression being executed).

#include <stdexcept>
#include <string>

#include "grammar/source.hpp"

namespace slp {

class EvaluationError : public std::runtime_error {
 public:
  EvaluationError(SourceRange range, const std::string& message)
      : std::runtime_error(message), range_(std::move(range)) {}

  const SourceRange& range() const { return range_; }

 private:
  SourceRange range_;
};

}  // namespace slp
