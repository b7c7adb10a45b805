#pragma once
// The grammar of the definition files (files.md), bottom-up, one rule per line. Included only from
// grammar/*.cpp and the tests. The messages for failed `must<>` points are in
// definition_messages.hpp; the actions that collect the items are in definition_actions.hpp.
//
// Choices where files.md is silent (docs/definitions.md):
// - `#` starts a comment to the end of the line wherever whitespace may stand.
// - Between items any whitespace and at most one comma; inside a vector likewise.
// - Extension lines (`size`, `range`, `met`, `free`, `gate`, `mask`) are line-based: one per
//   line, the keyword followed on the same line by its content; a size function runs to the end of
//   the line or a `#`.
// - Counts, addresses and activation numbers are whole numbers without a sign.

#include <tao/pegtl.hpp>

namespace slp::definition_grammar {

using namespace tao::pegtl;  // NOLINT: the grammar reads as PEG only with PEGTL's rule names

// clang-format off

// --- lexical ---
struct comment : seq< one< '#' >, star< not_one< '\n' > > > {};
struct ws : star< sor< space, comment > > {};
struct gap : plus< sor< space, comment > > {};
struct blanks : star< blank > {};
struct sep : seq< ws, opt< one< ',' >, ws > > {};
struct word_char : sor< alnum, one< '_', '.', '-', '+' > > {};
struct name_char : sor< alnum, one< '_' > > {};
// language.md: a letter, then letters, digits, `_ - .`, not ending in `-` or `.`.
struct name : seq< alpha, star< sor< name_char, seq< plus< one< '-', '.' > >, name_char > > >, not_at< one< '-', '.' > > > {};
struct digits : plus< digit > {};
struct exponent : seq< one< 'e', 'E' >, opt< one< '+', '-' > >, digits > {};
// `30`, `-5.0`, `.2`, `1e-3`, `+4` (language.md, numbers).
struct number : seq< opt< one< '+', '-' > >, sor< seq< digits, opt< one< '.' >, star< digit > > >, seq< one< '.' >, digits > >, opt< exponent >, not_at< word_char > > {};
struct whole : seq< digits, not_at< word_char > > {};
template< char... Cs > struct word : seq< istring< Cs... >, not_at< word_char > > {};
struct kw_size : word< 's', 'i', 'z', 'e' > {};
struct kw_range : word< 'r', 'a', 'n', 'g', 'e' > {};
struct kw_met : word< 'm', 'e', 't' > {};
struct kw_free : word< 'f', 'r', 'e', 'e' > {};
struct kw_gate : word< 'g', 'a', 't', 'e' > {};
struct kw_mask : word< 'm', 'a', 's', 'k' > {};
struct kw_to : word< 't', 'o' > {};
// The rest of a line, its line break included; always consumes something when not at the end.
struct line_rest : sor< eol, seq< any, until< eolf > > > {};

// --- vectors: `( n, n, ... )`; the number of components is checked by the record builder ---
struct vector_open : one< '(' > {};
struct vector_close : one< ')' > {};
struct component : seq< number > {};
struct first_component : seq< component > {};
struct component_after_comma : seq< component > {};
struct component_after_space : seq< component > {};
struct vector_end : seq< vector_close > {};
struct more_components : sor< seq< ws, one< ',' >, ws, must< component_after_comma > >, seq< gap, not_at< vector_close >, must< component_after_space > > > {};
struct vector : seq< vector_open, ws, sor< vector_close, seq< must< first_component >, star< more_components >, ws, must< vector_end > > > > {};

// --- sensor extension lines (files.md: size, range, met; free, gate, mask) ---
struct extension_start : seq< sor< kw_size, kw_range, kw_met, kw_free, kw_gate, kw_mask >, plus< blank >, not_at< sor< eolf, one< '#' > > > > {};
struct attribute_colon : one< ':' > {};
struct extension_attribute : seq< name > {};
struct size_attribute : seq< extension_attribute, blanks, attribute_colon > {};
struct size_expression : plus< not_one< '#', '\r', '\n' > > {};
struct size_line : seq< kw_size, blanks, opt< at< name, blanks, attribute_colon >, size_attribute >, blanks, must< size_expression > > {};
struct range_attribute : seq< extension_attribute > {};
struct range_low : seq< number > {};
struct range_to : seq< kw_to > {};
struct range_high : seq< number > {};
struct range_line : seq< kw_range, blanks, must< range_attribute >, blanks, must< attribute_colon >, blanks, must< range_low >, blanks, must< range_to >, blanks, must< range_high > > {};
struct met_attribute : seq< extension_attribute > {};
struct met_band : seq< number > {};
struct met_line : seq< kw_met, blanks, must< met_attribute >, blanks, must< attribute_colon >, blanks, must< met_band > > {};
struct free_attribute : seq< extension_attribute > {};
struct free_value : seq< number > {};
struct free_line : seq< kw_free, blanks, must< free_attribute >, blanks, must< attribute_colon >, blanks, must< free_value > > {};
struct gate_attribute : seq< extension_attribute > {};
struct gate_probability : seq< number > {};
struct gate_line : seq< kw_gate, blanks, must< gate_attribute >, blanks, must< attribute_colon >, blanks, must< gate_probability > > {};
// `mask ATTR: x y`: the components, names separated as items are; none is the builder's error.
struct mask_attribute : seq< extension_attribute > {};
struct mask_component : seq< name > {};
struct mask_components : opt< mask_component, star< blanks, opt< one< ',' >, blanks >, mask_component > > {};
struct mask_line : seq< kw_mask, blanks, must< mask_attribute >, blanks, must< attribute_colon >, blanks, mask_components > {};
struct extension_end : seq< opt< comment >, at< eolf > > {};
struct extension_line : seq< sor< size_line, range_line, met_line, free_line, gate_line, mask_line >, blanks, must< extension_end > > {};
struct skip_extension_line : plus< not_one< '\n' > > {};
struct extension_item : sor< try_catch< extension_line >, skip_extension_line > {};
struct extension_lines : star< ws, at< extension_start >, extension_item > {};
// In a sensor file nothing but an extension line can follow the noise: a keyword alone is one cut short.
struct sensor_file_extensions : star< ws, at< sor< kw_size, kw_range, kw_met, kw_free, kw_gate, kw_mask > >, extension_item > {};

// --- sensor description: the `.sen` content, and an itask sensor with its kind word ---
struct sensor_name : seq< name > {};
struct sensor_kind : seq< name > {};
struct sensor_address : seq< whole > {};
struct sensor_activation : seq< whole > {};
struct attribute_count : seq< whole > {};
struct attribute_name : seq< name > {};
struct attribute_names : star< attribute_name, sep > {};
struct sensor_vector : seq< vector > {};
struct first_sensor_vector : seq< sensor_vector > {};
struct sensor_vectors : seq< must< first_sensor_vector >, star< sep, sensor_vector > > {};
struct sensor_numbers : seq< must< sensor_address >, sep, must< sensor_activation >, sep, must< attribute_count >, sep > {};
struct sensor_body : seq< must< sensor_name >, sep, sensor_numbers, attribute_names, sensor_vectors > {};
struct itask_sensor : seq< must< sensor_name >, sep, must< sensor_kind >, sep, sensor_numbers, attribute_names, sensor_vectors, extension_lines > {};

// --- actuator description ---
struct actuator_name : seq< name > {};
struct actuator_address : seq< whole > {};
struct resolution_translational : seq< number > {};
struct resolution_rotational : seq< number > {};
struct repeatability_translational : seq< number > {};
struct repeatability_rotational : seq< number > {};
struct resolution : seq< must< resolution_translational >, sep, must< resolution_rotational > > {};
struct repeatability : seq< must< repeatability_translational >, sep, must< repeatability_rotational > > {};
struct actuator_body : seq< must< actuator_name >, sep, must< actuator_address >, sep, resolution, sep, repeatability > {};
// The actuator's reach (docs/definitions.md, "Reach"): `reach x: -800 to 800`, one axis a line.
struct kw_reach : word< 'r', 'e', 'a', 'c', 'h' > {};
struct reach_axis : seq< name > {};
struct reach_colon : one< ':' > {};
struct reach_low : seq< number > {};
struct reach_to : seq< kw_to > {};
struct reach_high : seq< number > {};
struct reach_line : seq< kw_reach, blanks, must< reach_axis >, blanks, must< reach_colon >, blanks, must< reach_low >, blanks, must< reach_to >, blanks, must< reach_high >, blanks, must< extension_end > > {};
// `reach`, a name and `:` on one line, or `reach`, an axis and a number (a colon left out): an
// actuator called `reach` still heads its relationship blocks (`reach force` and 16 numbers).
struct reach_axis_word : sor< word< 'x' >, word< 'y' >, word< 'z' > > {};
struct reach_start : seq< kw_reach, plus< blank >, sor< seq< name, blanks, one< ':' > >, seq< reach_axis_word, blanks, number > > > {};
struct reach_item : sor< try_catch< reach_line >, skip_extension_line > {};
struct reach_lines : star< ws, at< reach_start >, reach_item > {};

// --- relationship block: `ACTUATOR SENSOR` or `world SENSOR`, then 16 numbers ---
struct relationship_first : seq< name > {};
struct relationship_sensor : seq< name > {};
struct matrix_entry : seq< number > {};
struct matrix_end : not_at< number > {};
struct relationship : seq< must< relationship_first >, sep, must< relationship_sensor >, rep< 16, sep, must< matrix_entry > >, sep, must< matrix_end > > {};

// --- digital I/O lines (docs/definitions.md, "Digital I/O"): `output valve of gripper at 86 bit 0` ---
struct kw_output : word< 'o', 'u', 't', 'p', 'u', 't' > {};
struct kw_input : word< 'i', 'n', 'p', 'u', 't' > {};
struct kw_of : word< 'o', 'f' > {};
struct kw_at : word< 'a', 't' > {};
struct kw_bit : word< 'b', 'i', 't' > {};
struct io_direction : sor< kw_output, kw_input > {};
struct io_channel_name : seq< name > {};
struct io_of : seq< kw_of > {};
struct io_device_name : seq< name > {};
struct io_at : seq< kw_at > {};
struct io_address : seq< whole > {};
struct io_bit_word : seq< kw_bit > {};
struct io_bit : seq< whole > {};
// `output NAME` and a word on the same line: a relationship header is two names and numbers.
struct io_start : seq< io_direction, plus< blank >, name, plus< blank >, alpha > {};
struct io_line : seq< io_direction, blanks, must< io_channel_name >, blanks, must< io_of >, blanks, must< io_device_name >, blanks, must< io_at >, blanks, must< io_address >, blanks, must< io_bit_word >, blanks, must< io_bit >, blanks, must< extension_end > > {};
struct io_item : sor< try_catch< io_line >, skip_extension_line > {};

// --- compound sensors (docs/definitions.md, "Compound sensors"): `compound edges: width = btow of camera - wtob of camera`,
// then the attribute's correction pair, then extension lines ---
struct kw_compound : word< 'c', 'o', 'm', 'p', 'o', 'u', 'n', 'd' > {};
// `compound NAME:`: an actuator called `compound` still heads its relationship blocks (no colon).
struct compound_start : seq< kw_compound, plus< blank >, name, blanks, one< ':' > > {};
struct compound_sensor_name : seq< name > {};
struct compound_colon : one< ':' > {};
struct compound_attribute_name : seq< name > {};
struct compound_equals : one< '=' > {};
struct compound_expression : plus< not_one< '#', '\r', '\n' > > {};
struct compound_vector : seq< vector > {};
struct compound_first_vector : seq< compound_vector > {};
struct compound_second_vector : seq< compound_vector > {};
struct compound_line : seq< kw_compound, blanks, must< compound_sensor_name >, blanks, must< compound_colon >, blanks, must< compound_attribute_name >, blanks, must< compound_equals >, blanks, must< compound_expression >, ws, must< compound_first_vector >, sep, must< compound_second_vector > > {};
// After an error: the line and the lines of vectors after it (its correction).
struct skip_compound : seq< skip_extension_line, star< ws, at< one< '(' > >, skip_extension_line > > {};
struct compound_item : seq< sor< try_catch< compound_line >, skip_compound >, extension_lines > {};

// --- recovery: where parsing resumes after a syntax error ---
// The next line that starts with a name: a state, a position, an actuator or a relationship header.
struct skip_to_named_line : seq< line_rest, star< not_at< blanks, alpha >, not_at< eof >, line_rest > > {};
// A sensor's name, kind word and first number, or the lone actuator count.
struct sensor_resumes : seq< ws, sor< seq< name, sep, name, sep, digit >, seq< digits, blanks, opt< comment >, eolf > > > {};
struct skip_sensor : seq< line_rest, star< not_at< sensor_resumes >, not_at< eof >, line_rest > > {};
struct skip_actuator : seq< skip_to_named_line > {};
struct skip_relationship : seq< skip_to_named_line > {};
struct skip_to_extensions : star< not_at< blanks, extension_start >, not_at< eof >, line_rest > {};

// --- files ---
struct sensor_file_end : eof {};
struct sensor_file : seq< ws, sor< try_catch< sensor_body >, skip_to_extensions >, sensor_file_extensions, ws, must< sensor_file_end > > {};

struct actuator_file_end : eof {};
struct actuator_file : seq< ws, actuator_body, reach_lines, ws, must< actuator_file_end > > {};

struct sensor_count : seq< whole > {};
struct actuator_count : seq< whole > {};
struct actuator_starts : seq< name, blanks, opt< one< ',' >, blanks >, digit > {};  // name and address on one line
struct itask_sensors : star< sep, at< alpha >, sor< try_catch< itask_sensor >, skip_sensor > > {};
struct itask_actuators : star< sep, at< actuator_starts >, sor< try_catch< actuator_body, reach_lines >, skip_actuator > > {};
struct itask_relationships : star< sep, at< alpha >, sor< seq< at< io_start >, io_item >, seq< at< compound_start >, compound_item >, try_catch< relationship >, skip_relationship > > {};
struct itask_end : eof {};  // after the relationship blocks and I/O lines
struct installed_task_file : seq< ws, must< sensor_count >, itask_sensors, sep, must< actuator_count >, itask_actuators, itask_relationships, ws, must< itask_end > > {};

struct state_name : seq< name > {};
struct departure : seq< vector > {};
struct system_noise : seq< vector > {};
struct tolerance : seq< vector > {};
struct state_block : seq< must< state_name >, sep, must< departure >, sep, must< system_noise >, sep, must< tolerance > > {};
struct state_file : seq< star< sep, not_at< eof >, sor< try_catch< state_block >, skip_to_named_line > >, sep, eof > {};

struct position_name : seq< name > {};
struct pose : seq< vector > {};
struct position_line : seq< must< position_name >, sep, must< pose > > {};
struct positions_file : seq< star< sep, not_at< eof >, sor< try_catch< position_line >, skip_to_named_line > >, sep, eof > {};

// clang-format on

}  // namespace slp::definition_grammar
