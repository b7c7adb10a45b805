#pragma once
// The error thrown when a definition of the cell is invalid (files.md). It names the item so that
// the interpreter can point at the record the item came from.

#include <stdexcept>
#include <string>
#include <string_view>

namespace slp {

enum class DefinitionKind { sensor, attribute, actuator, relationship, state, position, task, io_channel };

// "sensor", "attribute", ...: the word a message uses for the kind.
std::string_view to_string(DefinitionKind kind);

class DefinitionError : public std::runtime_error {
 public:
  // `name` as spelled in the definition; `owner` the sensor of an attribute (else empty). For a
  // relationship block, `name` is its header, e.g. "puma camera".
  DefinitionError(DefinitionKind kind, std::string name, const std::string& message, std::string owner = {})
      : std::runtime_error(message), kind_(kind), name_(std::move(name)), owner_(std::move(owner)) {}

  DefinitionKind kind() const { return kind_; }
  const std::string& name() const { return name_; }
  const std::string& owner() const { return owner_; }

 private:
  DefinitionKind kind_;
  std::string name_;
  std::string owner_;
};

}  // namespace slp
