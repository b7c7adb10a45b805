#pragma once
// What a user reads when a `must<>` point of the definition grammar fails, apart from the rules
// (docs/style.md). `{name}` is the item being read (a sensor, actuator, state, or the two names of a
// relationship header); `{row}` and `{column}` are the matrix entry that is missing. A message
// that starts with "expected" gets ", found ..." appended where it is reported.

#include "grammar/definition_rules.hpp"

namespace slp::definition_grammar {

template <class Rule>
inline constexpr const char* message = nullptr;

// clang-format off
template <> inline constexpr const char* message<first_component> = "expected a number";
template <> inline constexpr const char* message<component_after_comma> = "expected a number";
template <> inline constexpr const char* message<component_after_space> = "expected `,`, a number or `)`";
template <> inline constexpr const char* message<vector_end> = "expected `,` or `)`";

template <> inline constexpr const char* message<sensor_name> = "expected the name of a sensor";
template <> inline constexpr const char* message<sensor_kind> = "expected `static` or `dynamic` after sensor `{name}`";
template <> inline constexpr const char* message<sensor_address> = "expected the bus address of sensor `{name}` (a whole number)";
template <> inline constexpr const char* message<sensor_activation> = "expected the activation number of sensor `{name}` (a whole number)";
template <> inline constexpr const char* message<attribute_count> = "expected the attribute count of sensor `{name}` (a whole number)";
template <> inline constexpr const char* message<first_sensor_vector> = "expected an attribute name, or `(` to start the corrections of sensor `{name}`";
template <> inline constexpr const char* message<sensor_file_end> = "expected an extension line (`size`, `range`, `met`, `free`, `gate` or `mask`) or the end of the file";

template <> inline constexpr const char* message<size_expression> = "expected a size function (an expression in `error`)";
template <> inline constexpr const char* message<range_attribute> = "expected the name of an attribute of sensor `{name}`";
template <> inline constexpr const char* message<met_attribute> = "expected the name of an attribute of sensor `{name}`";
template <> inline constexpr const char* message<free_attribute> = "expected the name of an attribute of sensor `{name}`";
template <> inline constexpr const char* message<gate_attribute> = "expected the name of an attribute of sensor `{name}`";
template <> inline constexpr const char* message<mask_attribute> = "expected the name of an attribute of sensor `{name}`";
template <> inline constexpr const char* message<attribute_colon> = "expected `:` after the attribute name";
template <> inline constexpr const char* message<range_low> = "expected a number, the low end of the range";
template <> inline constexpr const char* message<range_to> = "expected `to` between the two ends of the range";
template <> inline constexpr const char* message<range_high> = "expected a number, the high end of the range";
template <> inline constexpr const char* message<met_band> = "expected a number, the band within which the attribute counts as achieved";
template <> inline constexpr const char* message<free_value> = "expected a number, what the attribute reads in free space";
template <> inline constexpr const char* message<gate_probability> = "expected a number, the probability within which a fused reading is believed (more than 0 and less than 1)";
template <> inline constexpr const char* message<extension_end> = "expected the end of the line";

template <> inline constexpr const char* message<actuator_name> = "expected the name of an actuator";
template <> inline constexpr const char* message<actuator_address> = "expected the bus address of actuator `{name}` (a whole number)";
template <> inline constexpr const char* message<resolution_translational> = "expected the translational resolution of actuator `{name}` (mm)";
template <> inline constexpr const char* message<resolution_rotational> = "expected the rotational resolution of actuator `{name}` (degrees)";
template <> inline constexpr const char* message<repeatability_translational> = "expected the translational repeatability of actuator `{name}` (mm)";
template <> inline constexpr const char* message<repeatability_rotational> = "expected the rotational repeatability of actuator `{name}` (degrees)";
template <> inline constexpr const char* message<actuator_file_end> = "expected the end of the file after actuator `{name}`";
template <> inline constexpr const char* message<reach_axis> = "expected the axis of the reach of actuator `{name}` (`x`, `y` or `z`)";
template <> inline constexpr const char* message<reach_colon> = "expected `:` after the axis of the reach";
template <> inline constexpr const char* message<reach_low> = "expected a number, the low end of the reach (mm)";
template <> inline constexpr const char* message<reach_to> = "expected `to` between the two ends of the reach";
template <> inline constexpr const char* message<reach_high> = "expected a number, the high end of the reach (mm)";

template <> inline constexpr const char* message<sensor_count> = "expected the number of sensors";
template <> inline constexpr const char* message<actuator_count> = "expected another sensor or the number of actuators";
template <> inline constexpr const char* message<relationship_first> = "expected a relationship header: an actuator name or `world`, then a sensor name";
template <> inline constexpr const char* message<relationship_sensor> = "expected the name of a sensor after `{name}` in a relationship header";
template <> inline constexpr const char* message<matrix_entry> = "expected a number for row {row}, column {column} of the matrix of `{name}`";
template <> inline constexpr const char* message<matrix_end> = "the matrix of `{name}` has more than 16 numbers";
template <> inline constexpr const char* message<itask_end> = "expected a relationship block (`ACTUATOR SENSOR` or `world SENSOR`, then 16 numbers), an I/O line, a compound sensor or the end of the file";

template <> inline constexpr const char* message<io_channel_name> = "expected the name of the {name} channel";
template <> inline constexpr const char* message<io_of> = "expected `of` and the device after {name}";
template <> inline constexpr const char* message<io_device_name> = "expected the name of the device of {name}";
template <> inline constexpr const char* message<io_at> = "expected `at` and the bus address of {name}";
template <> inline constexpr const char* message<io_address> = "expected the bus address of {name} (a whole number)";
template <> inline constexpr const char* message<io_bit_word> = "expected `bit` and the bit of {name} on its slave";
template <> inline constexpr const char* message<io_bit> = "expected the bit of {name} on its slave (a whole number)";

template <> inline constexpr const char* message<compound_sensor_name> = "expected the name of the compound sensor after `compound`";
template <> inline constexpr const char* message<compound_colon> = "expected `:` after the name of compound sensor `{name}`";
template <> inline constexpr const char* message<compound_attribute_name> = "expected the name of an attribute of compound sensor `{name}`";
template <> inline constexpr const char* message<compound_equals> = "expected `=` and what {name} reads";
template <> inline constexpr const char* message<compound_expression> = "expected what {name} reads: attributes of sensors with constant factors, as `btow OF camera - wtob OF camera`";
template <> inline constexpr const char* message<compound_first_vector> = "expected `(` to start the correction of {name}: `(translation), (rotation axis)`";
template <> inline constexpr const char* message<compound_second_vector> = "expected `(` to start the rotation axis of the correction of {name}";

template <> inline constexpr const char* message<state_name> = "expected the name of a state";
template <> inline constexpr const char* message<departure> = "expected `(` to start the departure vector of state `{name}`";
template <> inline constexpr const char* message<system_noise> = "expected `(` to start the system noise vector of state `{name}`";
template <> inline constexpr const char* message<tolerance> = "expected `(` to start the tolerance vector of state `{name}`";

template <> inline constexpr const char* message<position_name> = "expected the name of a state";
template <> inline constexpr const char* message<pose> = "expected `(` to start the coordinates of `{name}`";
// clang-format on

}  // namespace slp::definition_grammar
