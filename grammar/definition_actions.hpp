#pragma once
// The actions that collect a definition file's items into a Collector, and the control that turns
// a failed `must<>` point into a diagnostic. Actions only collect; counts, sizes and names are
// checked afterwards (definition_build.hpp).

#include <algorithm>
#include <charconv>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

#include <fmt/format.h>
#include <tao/pegtl.hpp>

#include "grammar/definition_collector.hpp"
#include "grammar/definition_messages.hpp"
#include "grammar/definition_rules.hpp"

namespace slp::definition_grammar {

template <class Rule>
struct control : normal<Rule> {
  // A rule with a message is a `must<>` point: rewind when it fails, so the error points at the
  // start of the offending item rather than somewhere inside it.
  template <apply_mode A, rewind_mode M, template <class...> class Action, template <class...> class Control,
            class ParseInput, class... States>
  [[nodiscard]] static bool match(ParseInput& in, States&&... st) {
    constexpr rewind_mode mode = message<Rule> != nullptr ? rewind_mode::required : M;
    return normal<Rule>::template match<A, mode, Action, Control>(in, st...);
  }

  template <class ParseInput>
  [[noreturn]] static void raise(const ParseInput& in, Collector& c) {
    static_assert(message<Rule> != nullptr, "every must<> point of the definition grammar needs a message");
    c.syntax_error(in.current(), fmt::format(fmt::runtime(message<Rule>), fmt::arg("name", c.subject),
                                             fmt::arg("row", c.matrix_entries / 4 + 1),
                                             fmt::arg("column", c.matrix_entries % 4 + 1)));
    throw parse_error("syntax error in a definition file", in);
  }
};

template <class Rule>
struct action : nothing<Rule> {};

namespace detail {

inline bool at_end(const char* end, const Collector& c) {
  return end == c.file.text().data() + c.file.text().size();
}

inline RawSensor* current_sensor(Collector& c) {
  return c.raw.sensors.empty() || c.extensions_to_compound ? nullptr : &c.raw.sensors.back();
}

// The compound line extension lines now follow, if any.
inline RawCompound* current_compound(Collector& c) {
  return c.raw.compounds.empty() || !c.extensions_to_compound ? nullptr : &c.raw.compounds.back();
}

// A skip after a syntax error that ran to the end of the file: what is missing there is no news.
struct skip_action {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    if (at_end(in.end(), c)) c.gave_up = true;
  }
};

}  // namespace detail

// --- tokens ---
template <>
struct action<name> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.last_name = c.make_name(in.string_view(), in.begin());
  }
};

template <>
struct action<number> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    std::string_view text = in.string_view();
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars takes no `+`
    double value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    (void)end;
    c.last_number_range = c.range(in.begin(), in.end());
    if (error == std::errc::result_out_of_range) {
      // Too large or too small for a double (`1e999`, `1e-400`), as in programs: an error, but
      // not one that stops the parse.
      value = 0;
      c.number_out_of_range(in.string_view(), c.last_number_range);
    }
    c.last_number = value;
  }
};

template <>
struct action<whole> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    const std::string_view text = in.string_view();
    long long value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error == std::errc::result_out_of_range) value = std::numeric_limits<long long>::max();
    (void)end;
    c.last_whole = {std::string(text), value, c.range(in.begin(), in.end())};
  }
};

// --- vectors ---
template <>
struct action<vector_open> {
  static void apply0(Collector& c) { c.components.clear(); }
};

template <>
struct action<component> {
  static void apply0(Collector& c) { c.components.push_back(c.last_number); }
};

template <>
struct action<vector> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.last_vector = {c.components, c.range(in.begin(), in.end())};
  }
};

// --- sensors ---
template <>
struct action<sensor_name> {
  static void apply0(Collector& c) {
    c.raw.sensors.emplace_back();
    c.raw.sensors.back().name = c.last_name;
    c.subject = c.last_name.spelling;
    c.extensions_to_compound = false;
  }
};

template <>
struct action<sensor_kind> {
  static void apply0(Collector& c) { c.raw.sensors.back().kind_word = c.last_name; }
};

template <>
struct action<sensor_address> {
  static void apply0(Collector& c) { c.raw.sensors.back().address = c.last_whole; }
};

template <>
struct action<sensor_activation> {
  static void apply0(Collector& c) { c.raw.sensors.back().activation = c.last_whole; }
};

template <>
struct action<attribute_count> {
  static void apply0(Collector& c) { c.raw.sensors.back().attribute_count = c.last_whole; }
};

template <>
struct action<attribute_name> {
  static void apply0(Collector& c) { c.raw.sensors.back().attribute_names.push_back(c.last_name); }
};

template <>
struct action<sensor_vector> {
  static void apply0(Collector& c) { c.raw.sensors.back().vectors.push_back(c.last_vector); }
};

struct complete_sensor {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.sensors.back().complete = true;
    c.raw.sensors.back().range = c.range(in.begin(), in.end());
  }
};
template <>
struct action<sensor_body> : complete_sensor {};
template <>
struct action<itask_sensor> : complete_sensor {};

// --- extension lines ---
struct start_extension_line {
  static void apply0(Collector& c) { c.line_attribute.reset(); }
};
template <>
struct action<kw_size> : start_extension_line {};
template <>
struct action<kw_range> : start_extension_line {};
template <>
struct action<kw_met> : start_extension_line {};
template <>
struct action<kw_free> : start_extension_line {};
template <>
struct action<kw_gate> : start_extension_line {};
template <>
struct action<kw_mask> {
  static void apply0(Collector& c) {
    c.line_attribute.reset();
    c.line_components.clear();
  }
};

template <>
struct action<extension_attribute> {
  static void apply0(Collector& c) { c.line_attribute = c.last_name; }
};

template <>
struct action<size_expression> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    std::string_view text = in.string_view();
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
      text.remove_suffix(1);
    c.line_expression = std::string(text);
    c.line_expression_range = c.range(in.begin(), in.begin() + text.size());
  }
};

template <>
struct action<range_low> {
  static void apply0(Collector& c) { c.line_low = c.last_number; }
};

template <>
struct action<size_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    SizeFunctionRecord line{c.line_attribute, c.line_expression, c.line_expression_range,
                            c.range(in.begin(), in.end())};
    if (RawSensor* sensor = detail::current_sensor(c)) sensor->size_functions.push_back(std::move(line));
    if (RawCompound* compound = detail::current_compound(c))
      compound->size_functions.push_back(std::move(line));
  }
};

template <>
struct action<range_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    if (!c.line_attribute) return;
    if (RawSensor* sensor = detail::current_sensor(c))
      sensor->ranges.push_back({*c.line_attribute, c.line_low, c.last_number, c.range(in.begin(), in.end())});
    if (RawCompound* compound = detail::current_compound(c))
      compound->ranges.push_back(
          {*c.line_attribute, c.line_low, c.last_number, c.range(in.begin(), in.end())});
  }
};

template <>
struct action<met_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    if (!c.line_attribute) return;
    if (RawSensor* sensor = detail::current_sensor(c))
      sensor->met_bands.push_back({*c.line_attribute, c.last_number, c.range(in.begin(), in.end())});
    if (RawCompound* compound = detail::current_compound(c))
      compound->met_bands.push_back({*c.line_attribute, c.last_number, c.range(in.begin(), in.end())});
  }
};

template <>
struct action<free_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    if (!c.line_attribute) return;
    if (RawSensor* sensor = detail::current_sensor(c))
      sensor->free_readings.push_back({*c.line_attribute, c.last_number, c.range(in.begin(), in.end())});
    if (RawCompound* compound = detail::current_compound(c))
      compound->free_readings.push_back({*c.line_attribute, c.last_number, c.range(in.begin(), in.end())});
  }
};

template <>
struct action<gate_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    if (RawSensor* sensor = detail::current_sensor(c); sensor && c.line_attribute) {
      sensor->gates.push_back({*c.line_attribute, c.last_number, c.range(in.begin(), in.end())});
    }
  }
};

template <>
struct action<mask_component> {
  static void apply0(Collector& c) { c.line_components.push_back(c.last_name); }
};

template <>
struct action<mask_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    if (!c.line_attribute) return;
    MaskRecord mask{*c.line_attribute, c.line_components, {}, c.range(in.begin(), in.end())};
    if (RawSensor* sensor = detail::current_sensor(c)) sensor->masks.push_back(mask);
    if (RawCompound* compound = detail::current_compound(c)) compound->masks.push_back(std::move(mask));
  }
};

// --- actuators ---
template <>
struct action<actuator_name> {
  static void apply0(Collector& c) {
    c.raw.actuators.emplace_back();
    c.raw.actuators.back().name = c.last_name;
    c.subject = c.last_name.spelling;
  }
};

template <>
struct action<actuator_address> {
  static void apply0(Collector& c) { c.raw.actuators.back().address = c.last_whole; }
};

template <>
struct action<resolution_translational> {
  static void apply0(Collector& c) { c.raw.actuators.back().resolution.translational = c.last_number; }
};

template <>
struct action<resolution_rotational> {
  static void apply0(Collector& c) { c.raw.actuators.back().resolution.rotational = c.last_number; }
};

template <>
struct action<resolution> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.actuators.back().resolution.range = c.range(in.begin(), in.end());
  }
};

template <>
struct action<repeatability_translational> {
  static void apply0(Collector& c) { c.raw.actuators.back().repeatability.translational = c.last_number; }
};

template <>
struct action<repeatability_rotational> {
  static void apply0(Collector& c) { c.raw.actuators.back().repeatability.rotational = c.last_number; }
};

template <>
struct action<repeatability> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.actuators.back().repeatability.range = c.range(in.begin(), in.end());
  }
};

template <>
struct action<actuator_body> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.actuators.back().complete = true;
    c.raw.actuators.back().range = c.range(in.begin(), in.end());
  }
};

// --- installed task ---
template <>
struct action<sensor_count> {
  static void apply0(Collector& c) { c.raw.sensor_count = c.last_whole; }
};

template <>
struct action<kw_reach> : start_extension_line {};

template <>
struct action<reach_axis> {
  static void apply0(Collector& c) { c.line_attribute = c.last_name; }
};

template <>
struct action<reach_low> {
  static void apply0(Collector& c) { c.line_low = c.last_number; }
};

template <>
struct action<reach_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    if (!c.raw.actuators.empty() && c.line_attribute) {
      c.raw.actuators.back().reach.push_back(
          {*c.line_attribute, c.line_low, c.last_number, c.range(in.begin(), in.end())});
    }
  }
};

template <>
struct action<actuator_count> {
  static void apply0(Collector& c) { c.raw.actuator_count = c.last_whole; }
};

template <>
struct action<relationship_first> {
  static void apply0(Collector& c) {
    c.raw.relationships.emplace_back();
    c.raw.relationships.back().first = c.last_name;
    c.subject = c.last_name.spelling;
    c.matrix_entries = 0;
  }
};

template <>
struct action<relationship_sensor> {
  static void apply0(Collector& c) {
    RawRelationship& r = c.raw.relationships.back();
    r.second = c.last_name;
    r.header_range = r.first.range;
    r.header_range.end = r.second.range.end;
    c.subject = r.first.spelling + " " + r.second.spelling;
  }
};

template <>
struct action<matrix_entry> {
  static void apply0(Collector& c) {
    RawRelationship& r = c.raw.relationships.back();
    r.numbers.push_back(c.last_number);
    if (r.numbers.size() == 1) r.matrix_range = c.last_number_range;
    r.matrix_range.end = c.last_number_range.end;
    ++c.matrix_entries;
  }
};

template <>
struct action<relationship> {
  static void apply0(Collector& c) { c.raw.relationships.back().complete = true; }
};

// --- digital I/O lines ---
template <>
struct action<io_direction> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.io.emplace_back();
    c.raw.io.back().output = (in.string_view()[0] | 0x20) == 'o';
    c.subject = c.raw.io.back().output ? "the output" : "the input";
  }
};

template <>
struct action<io_channel_name> {
  static void apply0(Collector& c) {
    RawIo& io = c.raw.io.back();
    io.channel = c.last_name;
    c.subject = fmt::format("{} `{}`", io.output ? "output" : "input", io.channel.spelling);
  }
};

template <>
struct action<io_device_name> {
  static void apply0(Collector& c) {
    RawIo& io = c.raw.io.back();
    io.device = c.last_name;
    c.subject = fmt::format("{} `{}` of `{}`", io.output ? "output" : "input", io.channel.spelling,
                            io.device.spelling);
  }
};

template <>
struct action<io_address> {
  static void apply0(Collector& c) { c.raw.io.back().address = c.last_whole; }
};

template <>
struct action<io_bit> {
  static void apply0(Collector& c) { c.raw.io.back().bit = c.last_whole; }
};

template <>
struct action<io_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    RawIo& io = c.raw.io.back();
    io.complete = true;
    std::string_view text = in.string_view();
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
      text.remove_suffix(1);
    io.range = c.range(in.begin(), in.begin() + text.size());
  }
};

// --- compound sensors ---
template <>
struct action<compound_sensor_name> {
  static void apply0(Collector& c) {
    c.raw.compounds.emplace_back();
    c.raw.compounds.back().sensor = c.last_name;
    c.subject = c.last_name.spelling;
    c.extensions_to_compound = true;
  }
};

template <>
struct action<compound_attribute_name> {
  static void apply0(Collector& c) {
    RawCompound& compound = c.raw.compounds.back();
    compound.attribute = c.last_name;
    c.subject = fmt::format("`{} OF {}`", compound.attribute.spelling, compound.sensor.spelling);
  }
};

template <>
struct action<compound_expression> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    std::string_view text = in.string_view();
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r'))
      text.remove_suffix(1);
    RawCompound& compound = c.raw.compounds.back();
    compound.expression = std::string(text);
    compound.expression_range = c.range(in.begin(), in.begin() + text.size());
  }
};

template <>
struct action<compound_vector> {
  static void apply0(Collector& c) { c.raw.compounds.back().vectors.push_back(c.last_vector); }
};

template <>
struct action<compound_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    RawCompound& compound = c.raw.compounds.back();
    compound.complete = true;
    compound.range = c.range(in.begin(), in.end());
  }
};

// --- states and positions ---
template <>
struct action<state_name> {
  static void apply0(Collector& c) {
    c.raw.states.emplace_back();
    c.raw.states.back().name = c.last_name;
    c.subject = c.last_name.spelling;
  }
};

template <>
struct action<departure> {
  static void apply0(Collector& c) { c.raw.states.back().departure = c.last_vector; }
};

template <>
struct action<system_noise> {
  static void apply0(Collector& c) { c.raw.states.back().system_noise = c.last_vector; }
};

template <>
struct action<tolerance> {
  static void apply0(Collector& c) { c.raw.states.back().tolerance = c.last_vector; }
};

template <>
struct action<state_block> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.states.back().complete = true;
    c.raw.states.back().range = c.range(in.begin(), in.end());
  }
};

template <>
struct action<position_name> {
  static void apply0(Collector& c) {
    c.raw.positions.emplace_back();
    c.raw.positions.back().name = c.last_name;
    c.subject = c.last_name.spelling;
  }
};

template <>
struct action<pose> {
  static void apply0(Collector& c) { c.raw.positions.back().pose = c.last_vector; }
};

template <>
struct action<position_line> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.positions.back().complete = true;
    c.raw.positions.back().range = c.range(in.begin(), in.end());
  }
};

// --- recovery ---
template <>
struct action<skip_to_named_line> : detail::skip_action {};
template <>
struct action<skip_to_extensions> : detail::skip_action {};

template <>
struct action<skip_sensor> {
  template <class ActionInput>
  static void apply(const ActionInput& in, Collector& c) {
    c.raw.sensors_skipped = true;
    detail::skip_action::apply(in, c);
  }
};

template <>
struct action<skip_actuator> {
  static void apply0(Collector& c) { c.raw.actuators_skipped = true; }
};

template <>
struct action<skip_relationship> {
  static void apply0(Collector& c) { c.raw.relationships_skipped = true; }
};

}  // namespace slp::definition_grammar
