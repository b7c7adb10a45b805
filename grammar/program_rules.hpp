#pragma once
// The PEGTL grammar of `.slp` programs (language.md). Included only by grammar/*.cpp and the
// grammar test. One rule per line, bottom-up. The rules inside `must<>` have their messages in
// program_messages.hpp; the actions that build the AST are in parse.cpp; the rules that exist only
// so a message has something to attach to are marked "for the message".
//
// Layout: every token rule eats the blanks after it, never a line break; a line break is eaten
// only by `end_of_line` and by `continuation` (after `,`, `(` and `AND`, language.md).

#include <string_view>

#include <tao/pegtl.hpp>
#include <tao/pegtl/contrib/analyze_traits.hpp>

#include "names/names.hpp"

namespace slp::program_rules {

using namespace tao::pegtl;

// Thrown after a syntax error has been recorded; the statement around it is skipped.
struct syntax_error {};

// --- Layout -------------------------------------------------------------------------------------

struct blank : one<' ', '\t'> {};
struct blanks : star<blank> {};
struct comment : seq<one<'#'>, star<not_one<'\n'>>> {};
struct end_of_line : seq<blanks, opt<comment>, sor<eol, eof>> {};
struct blank_line : seq<blanks, opt<comment>, eol> {};
struct end_of_file : seq<blanks, opt<comment>, eof> {};
struct continuation : star<sor<blank, comment, eol>> {};

// --- Names and keywords -------------------------------------------------------------------------

// language.md, *Names*: a letter, then letters, digits, `_`, `-` and `.`, not ending in `-` or `.`.
struct name_char : ranges<'a', 'z', 'A', 'Z', '0', '9', '_'> {};
struct name_joiner : seq<plus<one<'-', '.'>>, name_char> {};
struct name_continues : sor<name_char, name_joiner> {};
struct name_token : seq<alpha, star<name_continues>> {};
struct name : seq<name_token, blanks> {};

// A keyword is a whole word in any case; `spelling` is how messages write it.
template <typename Word>
struct keyword;
template <char... Cs>
struct keyword<ascii::istring<Cs...>> : seq<ascii::istring<Cs...>, not_at<name_continues>, blanks> {
  static constexpr char upper[] = {static_cast<char>(Cs >= 'a' && Cs <= 'z' ? Cs - 'a' + 'A' : Cs)..., '\0'};
  static constexpr std::string_view spelling{upper, sizeof...(Cs)};
};

struct kw_abort : keyword<TAO_PEGTL_ISTRING("abort")> {};
struct kw_acceleration : keyword<TAO_PEGTL_ISTRING("acceleration")> {};
struct kw_achieving : keyword<TAO_PEGTL_ISTRING("achieving")> {};
struct kw_actuator : keyword<TAO_PEGTL_ISTRING("actuator")> {};
struct kw_and : keyword<TAO_PEGTL_ISTRING("and")> {};
struct kw_as : keyword<TAO_PEGTL_ISTRING("as")> {};
struct kw_at : keyword<TAO_PEGTL_ISTRING("at")> {};
struct kw_between : keyword<TAO_PEGTL_ISTRING("between")> {};
struct kw_by : keyword<TAO_PEGTL_ISTRING("by")> {};
struct kw_define : keyword<TAO_PEGTL_ISTRING("define")> {};
struct kw_else : keyword<TAO_PEGTL_ISTRING("else")> {};
struct kw_emergency : keyword<TAO_PEGTL_ISTRING("emergency")> {};
struct kw_end : keyword<TAO_PEGTL_ISTRING("end")> {};
struct kw_error : keyword<TAO_PEGTL_ISTRING("error")> {};
struct kw_failure : keyword<TAO_PEGTL_ISTRING("failure")> {};
struct kw_feed_forward : keyword<TAO_PEGTL_ISTRING("feed-forward")> {};
struct kw_for : keyword<TAO_PEGTL_ISTRING("for")> {};
struct kw_from : keyword<TAO_PEGTL_ISTRING("from")> {};
struct kw_halt : keyword<TAO_PEGTL_ISTRING("halt")> {};
struct kw_if : keyword<TAO_PEGTL_ISTRING("if")> {};
struct kw_in : keyword<TAO_PEGTL_ISTRING("in")> {};
struct kw_index : keyword<TAO_PEGTL_ISTRING("index")> {};
struct kw_indexed : keyword<TAO_PEGTL_ISTRING("indexed")> {};
struct kw_indexing : keyword<TAO_PEGTL_ISTRING("indexing")> {};
struct kw_initialize : keyword<TAO_PEGTL_ISTRING("initialize")> {};
struct kw_let : keyword<TAO_PEGTL_ISTRING("let")> {};
struct kw_local : keyword<TAO_PEGTL_ISTRING("local")> {};
struct kw_mean : keyword<TAO_PEGTL_ISTRING("mean")> {};
struct kw_measurement : keyword<TAO_PEGTL_ISTRING("measurement")> {};
struct kw_move : keyword<TAO_PEGTL_ISTRING("move")> {};
struct kw_noise : keyword<TAO_PEGTL_ISTRING("noise")> {};
struct kw_not : keyword<TAO_PEGTL_ISTRING("not")> {};
struct kw_of : keyword<TAO_PEGTL_ISTRING("of")> {};
struct kw_offset : keyword<TAO_PEGTL_ISTRING("offset")> {};
struct kw_or : keyword<TAO_PEGTL_ISTRING("or")> {};
struct kw_perform : keyword<TAO_PEGTL_ISTRING("perform")> {};
struct kw_position : keyword<TAO_PEGTL_ISTRING("position")> {};
struct kw_positions : keyword<TAO_PEGTL_ISTRING("positions")> {};
struct kw_print : keyword<TAO_PEGTL_ISTRING("print")> {};
struct kw_recovery : keyword<TAO_PEGTL_ISTRING("recovery")> {};
struct kw_repeat : keyword<TAO_PEGTL_ISTRING("repeat")> {};
struct kw_seconds : keyword<TAO_PEGTL_ISTRING("seconds")> {};
struct kw_set : keyword<TAO_PEGTL_ISTRING("set")> {};
struct kw_shift : keyword<TAO_PEGTL_ISTRING("shift")> {};
struct kw_simulate : keyword<TAO_PEGTL_ISTRING("simulate")> {};
struct kw_speed : keyword<TAO_PEGTL_ISTRING("speed")> {};
struct kw_states : keyword<TAO_PEGTL_ISTRING("states")> {};
struct kw_step : keyword<TAO_PEGTL_ISTRING("step")> {};
struct kw_steps : keyword<TAO_PEGTL_ISTRING("steps")> {};
struct kw_stop : keyword<TAO_PEGTL_ISTRING("stop")> {};
struct kw_straight : keyword<TAO_PEGTL_ISTRING("straight")> {};
struct kw_system : keyword<TAO_PEGTL_ISTRING("system")> {};
struct kw_task : keyword<TAO_PEGTL_ISTRING("task")> {};
struct kw_teach : keyword<TAO_PEGTL_ISTRING("teach")> {};
struct kw_then : keyword<TAO_PEGTL_ISTRING("then")> {};
struct kw_times : keyword<TAO_PEGTL_ISTRING("times")> {};
struct kw_to : keyword<TAO_PEGTL_ISTRING("to")> {};
struct kw_use : keyword<TAO_PEGTL_ISTRING("use")> {};
struct kw_wait : keyword<TAO_PEGTL_ISTRING("wait")> {};
struct kw_while : keyword<TAO_PEGTL_ISTRING("while")> {};
struct kw_with : keyword<TAO_PEGTL_ISTRING("with")> {};
struct kw_until : keyword<TAO_PEGTL_ISTRING("until")> {};
struct kw_try : keyword<TAO_PEGTL_ISTRING("try")> {};
struct kw_on : keyword<TAO_PEGTL_ISTRING("on")> {};
struct kw_retry : keyword<TAO_PEGTL_ISTRING("retry")> {};
struct kw_most : keyword<TAO_PEGTL_ISTRING("most")> {};
struct kw_raise : keyword<TAO_PEGTL_ISTRING("raise")> {};
struct kw_safety : keyword<TAO_PEGTL_ISTRING("safety")> {};
struct kw_when : keyword<TAO_PEGTL_ISTRING("when")> {};
struct kw_fault : keyword<TAO_PEGTL_ISTRING("fault")> {};
struct kw_message : keyword<TAO_PEGTL_ISTRING("message")> {};
struct kw_kind : keyword<TAO_PEGTL_ISTRING("kind")> {};
struct kw_contact : keyword<TAO_PEGTL_ISTRING("contact")> {};
struct kw_decimals : keyword<TAO_PEGTL_ISTRING("decimals")> {};
// Not reserved: a word only after `WITH n %` (a variable may be named `confidence`).
struct kw_confidence : keyword<TAO_PEGTL_ISTRING("confidence")> {};
struct kw_search : keyword<TAO_PEGTL_ISTRING("search")> {};
struct kw_around : keyword<TAO_PEGTL_ISTRING("around")> {};
struct kw_spiral : keyword<TAO_PEGTL_ISTRING("spiral")> {};
struct kw_raster : keyword<TAO_PEGTL_ISTRING("raster")> {};
// Not reserved: a word only after a search's pattern.
struct kw_remembering : keyword<TAO_PEGTL_ISTRING("remembering")> {};
struct kw_within : keyword<TAO_PEGTL_ISTRING("within")> {};
struct kw_mm : keyword<TAO_PEGTL_ISTRING("mm")> {};
struct kw_width : keyword<TAO_PEGTL_ISTRING("width")> {};
// The fault kinds of `ON` (language.md, *TRY*).
struct kw_servo : keyword<TAO_PEGTL_ISTRING("servo")> {};
struct kw_reading : keyword<TAO_PEGTL_ISTRING("reading")> {};
struct kw_conflict : keyword<TAO_PEGTL_ISTRING("conflict")> {};
struct kw_device : keyword<TAO_PEGTL_ISTRING("device")> {};
struct kw_guard : keyword<TAO_PEGTL_ISTRING("guard")> {};
struct kw_timeout : keyword<TAO_PEGTL_ISTRING("timeout")> {};
struct kw_any : keyword<TAO_PEGTL_ISTRING("any")> {};
// Digital I/O (language.md, *Digital I/O*).
struct kw_off : keyword<TAO_PEGTL_ISTRING("off")> {};
struct kw_is : keyword<TAO_PEGTL_ISTRING("is")> {};
struct kw_after : keyword<TAO_PEGTL_ISTRING("after")> {};
struct kw_input : keyword<TAO_PEGTL_ISTRING("input")> {};
// Not reserved: only a statement's first word (`SENSOR edge OFF`); a variable may be `sensor`.
struct kw_sensor : keyword<TAO_PEGTL_ISTRING("sensor")> {};

// The keywords a LET or FOR variable or a task may not be named (is_keyword(), parse.hpp): those
// that start a statement and those that stand next to an expression, where a variable of the same
// name would make the sentence ambiguous or its error unreadable. The others (`SPEED`, `OFFSET`,
// `ERROR`, ...) only ever follow another keyword and stay free for variables.
using reserved_keywords =
    type_list<kw_abort, kw_achieving, kw_and, kw_as, kw_between, kw_by, kw_define, kw_else, kw_emergency,
              kw_end, kw_feed_forward, kw_for, kw_from, kw_halt, kw_if, kw_in, kw_index, kw_indexed,
              kw_initialize, kw_let, kw_local, kw_move, kw_not, kw_of, kw_or, kw_perform, kw_print, kw_repeat,
              kw_seconds, kw_set, kw_shift, kw_simulate, kw_step, kw_steps, kw_straight, kw_task, kw_teach,
              kw_then, kw_times, kw_to, kw_use, kw_wait, kw_while, kw_with, kw_until, kw_try, kw_retry,
              kw_raise, kw_safety, kw_when, kw_search, kw_within>;

// A name in a position where any word will do: devices, states, sensors and attributes may be
// called like keywords (`MOVE puma TO end`; language.md, *Keywords are not reserved*).
struct actuator_name : seq<name> {};
struct state_name : seq<name> {};
struct sensor_name : seq<name> {};
struct attribute_name : seq<name> {};
struct object_name : seq<name> {};  // after OF in an expression: a sensor or a state
struct index_name : seq<name> {};   // the offset state of INDEXED BY and INDEX ... BY

// Digital I/O: a channel (`valve` OF gripper) and, after OF, its device.
struct channel_name : seq<name> {};
struct io_device_name : seq<name> {};

// Names that may not be keywords; the check is an action (parse.cpp) so that it can say so.
struct variable_is_not_keyword : success {};
struct task_is_not_keyword : success {};
struct variable_name : seq<name, variable_is_not_keyword> {};
struct task_name : seq<name, task_is_not_keyword> {};

// --- Literals -----------------------------------------------------------------------------------

// language.md, *Numbers*: `30`, `.2`, `1e-3`; the sign of `-5.0` and `+4` is a unary operator.
struct digits : plus<digit> {};
struct exponent : seq<one<'e', 'E'>, opt<one<'+', '-'>>, digits> {};
struct number : seq<sor<seq<digits, opt<one<'.'>, star<digit>>>, seq<one<'.'>, digits>>, opt<exponent>> {};
struct number_token : seq<number, blanks> {};

// language.md, *Strings*: one line, `\"` and `\\` the only escapes.
struct string_escaped : one<'"', '\\'> {};
struct string_escape : seq<one<'\\'>, must<string_escaped>> {};
struct string_plain : not_one<'"', '\\', '\n', '\r'> {};
struct string_close : one<'"'> {};
struct string_literal : seq<one<'"'>, star<sor<string_plain, string_escape>>, must<string_close>> {};
struct string_token : seq<string_literal, blanks> {};

// --- Expressions (language.md, *Expressions*) ---------------------------------------------------

struct test;
struct arith;
struct unary;
struct not_test;

struct open_paren : seq<one<'('>, continuation> {};
struct comma : seq<one<','>, continuation> {};
struct close_paren : seq<one<')'>, blanks> {};

// `(e)` groups, `(e1, ..., en)` is a vector.
struct group_first : seq<test> {};
struct group_next : seq<test> {};
struct group_close : seq<close_paren> {};  // for the message
struct parenthesised : seq<open_paren, must<group_first>, star<comma, must<group_next>>, must<group_close>> {
};

struct call_first : seq<test> {};
struct call_next : seq<test> {};
struct call_close : seq<close_paren> {};  // for the message
struct call_suffix : seq<open_paren, must<call_first>, star<comma, must<call_next>>, must<call_close>> {};
struct of_suffix : seq<kw_of, must<object_name>> {};
struct variable_suffix : success {};  // its action rejects keywords
struct name_primary : seq<name, sor<of_suffix, call_suffix, variable_suffix>> {};
struct primary : sor<number_token, parenthesised, name_primary> {};

struct negated_operand : seq<unary> {};
struct negation : seq<one<'-'>, blanks, must<negated_operand>> {};
struct affirmed_operand : seq<unary> {};
struct affirmation : seq<one<'+'>, blanks, must<affirmed_operand>> {};
struct unary : sor<negation, affirmation, primary> {};

struct multiply_operand : seq<unary> {};
struct divide_operand : seq<unary> {};
struct multiply_tail : seq<one<'*'>, blanks, must<multiply_operand>> {};
struct divide_tail : seq<one<'/'>, blanks, must<divide_operand>> {};
struct term : seq<unary, star<sor<multiply_tail, divide_tail>>> {};

struct add_operand : seq<term> {};
struct subtract_operand : seq<term> {};
struct add_tail : seq<one<'+'>, blanks, must<add_operand>> {};
struct subtract_tail : seq<one<'-'>, blanks, must<subtract_operand>> {};
struct arith : seq<term, star<sor<add_tail, subtract_tail>>> {};

struct equal_operand : seq<arith> {};
struct not_equal_operand : seq<arith> {};
struct less_operand : seq<arith> {};
struct less_equal_operand : seq<arith> {};
struct greater_operand : seq<arith> {};
struct greater_equal_operand : seq<arith> {};
struct less_equal_tail : seq<string<'<', '='>, blanks, must<less_equal_operand>> {};
struct not_equal_tail : seq<string<'<', '>'>, blanks, must<not_equal_operand>> {};
struct less_tail : seq<one<'<'>, blanks, must<less_operand>> {};
struct greater_equal_tail : seq<string<'>', '='>, blanks, must<greater_equal_operand>> {};
struct greater_tail : seq<one<'>'>, blanks, must<greater_operand>> {};
struct equal_tail : seq<one<'='>, blanks, must<equal_operand>> {};
struct comparison_tail
    : sor<less_equal_tail, not_equal_tail, less_tail, greater_equal_tail, greater_tail, equal_tail> {};
// `1 < x < 3`: comparisons do not chain (language.md); its action says how to write it.
struct chained_comparison : seq<comparison_tail> {};
struct comparison : seq<arith, opt<comparison_tail, opt<chained_comparison>>> {};

struct not_operand : seq<not_test> {};
struct negated_test : seq<kw_not, must<not_operand>> {};
struct not_test : sor<negated_test, comparison> {};
struct and_operand : seq<not_test> {};
struct and_tail : seq<kw_and, continuation, must<and_operand>> {};
struct and_test : seq<not_test, star<and_tail>> {};
struct or_operand : seq<and_test> {};
struct or_tail : seq<kw_or, must<or_operand>> {};
struct test : seq<and_test, star<or_tail>> {};

// A number-valued expression where the grammar wants one (LET, conditions, counts, set-points).
struct expression : seq<arith> {};

// Where the grammar wants a vector, every parenthesised list is one (language.md, *Vectors*).
struct vector_first : seq<arith> {};
struct vector_next : seq<arith> {};
struct vector_close : seq<close_paren> {};  // for the message
struct vector_literal
    : seq<open_paren, must<vector_first>, star<comma, must<vector_next>>, must<vector_close>> {};
struct vector : seq<vector_literal> {};

// --- Statement ends and block closers -----------------------------------------------------------

// `ENDIF` and the like, as other languages spell them: read as the closer, with an error that
// says how SLP spells it (so the block still ends there and nothing else is reported).
struct kw_endif : keyword<TAO_PEGTL_ISTRING("endif")> {};
struct kw_endrepeat : keyword<TAO_PEGTL_ISTRING("endrepeat")> {};
struct kw_endfor : keyword<TAO_PEGTL_ISTRING("endfor")> {};
struct kw_endwhile : keyword<TAO_PEGTL_ISTRING("endwhile")> {};
struct kw_endtask : keyword<TAO_PEGTL_ISTRING("endtask")> {};
struct kw_endtry : keyword<TAO_PEGTL_ISTRING("endtry")> {};
struct kw_endsafety : keyword<TAO_PEGTL_ISTRING("endsafety")> {};

struct end_if : seq<kw_end, kw_if> {
  static constexpr std::string_view opener = "IF";
  using joined = kw_endif;
};
struct end_repeat : seq<kw_end, kw_repeat> {
  static constexpr std::string_view opener = "REPEAT";
  using joined = kw_endrepeat;
};
struct end_for : seq<kw_end, kw_for> {
  static constexpr std::string_view opener = "FOR";
  using joined = kw_endfor;
};
struct end_while : seq<kw_end, kw_while> {
  static constexpr std::string_view opener = "WHILE";
  using joined = kw_endwhile;
};
struct end_task : seq<kw_end, kw_task> {
  static constexpr std::string_view opener = "TASK";
  using joined = kw_endtask;
};
struct end_try : seq<kw_end, kw_try> {
  static constexpr std::string_view opener = "TRY";
  using joined = kw_endtry;
};
struct end_safety : seq<kw_end, kw_safety> {
  static constexpr std::string_view opener = "SAFETY";
  using joined = kw_endsafety;
};
struct joined_closer
    : sor<kw_endif, kw_endrepeat, kw_endfor, kw_endwhile, kw_endtask, kw_endtry, kw_endsafety> {};
struct closer : sor<end_if, end_repeat, end_for, end_while, end_task, end_try, end_safety, kw_else, kw_on,
                    joined_closer> {};

// A statement ends at the end of its line or right before a closer on the same line, which
// allows `IF cycle = 25 THEN SIMULATE ... END IF` (language.md, *Simulation statements*).
struct statement_end : seq<blanks, sor<end_of_line, at<closer>>> {};
struct end_of_statement : seq<statement_end> {};  // for the message

// --- Definitions in force -----------------------------------------------------------------------

struct use_task_kind : seq<kw_task> {};
struct use_states_kind : seq<kw_states> {};
struct use_positions_kind : seq<kw_positions> {};
struct use_kind : sor<use_task_kind, use_states_kind, use_positions_kind> {};
struct use_path : seq<string_token> {};
struct use_statement : seq<kw_use, must<use_kind>, must<use_path>, must<end_of_statement>> {};

struct teach_statement : seq<kw_teach, must<state_name>, must<kw_as>, must<vector>, must<end_of_statement>> {
};

struct define_statement : seq<kw_define, must<state_name>, must<kw_as>, must<kw_position>, must<kw_of>,
                              must<actuator_name>, must<end_of_statement>> {};

// --- Sensor-level motion ------------------------------------------------------------------------

// `cond` is `expr IN attribute OF sensor`; `conds` is `cond { AND cond }` (language.md).
struct condition_value : seq<expression> {};
struct condition_in : seq<kw_in> {};  // for the message
struct condition
    : seq<condition_value, must<condition_in>, must<attribute_name>, must<kw_of>, must<sensor_name>> {};
struct first_condition : seq<condition> {};
struct next_condition : seq<condition> {};
// `WITH c % CONFIDENCE` after the conditions of a servo or a feed-forward (docs/language.md): the
// confidence its stop asks for, in percent.
struct confidence_value : seq<expression> {};          // for the message
struct confidence_percent : seq<one<'%'>, blanks> {};  // for the message
struct confidence_word : seq<kw_confidence> {};        // for the message
struct confidence_clause
    : seq<kw_with, must<confidence_value>, must<confidence_percent>, must<confidence_word>> {};
struct achieving : seq<kw_achieving, must<first_condition>, star<kw_and, continuation, must<next_condition>>,
                       opt<confidence_clause>> {};

struct end_after_conditions : seq<statement_end> {};  // for the message
struct end_after_target : seq<statement_end> {};      // for the message
struct end_after_index : seq<statement_end> {};       // for the message
struct end_after_straight : seq<statement_end> {};    // for the message
struct end_after_steps : seq<statement_end> {};       // for the message
struct end_after_by : seq<statement_end> {};          // for the message

struct achieving_part : seq<achieving, must<end_after_conditions>> {};
// A guarded motion: `UNTIL test` (language.md, *Guarded motion*).
struct until_test : seq<test> {};
struct end_after_until : seq<statement_end> {};  // for the message
struct until_part : seq<kw_until, must<until_test>, must<end_after_until>> {};
struct indexed_by : seq<kw_by> {};  // for the message
struct indexed : seq<kw_indexed, must<indexed_by>, must<index_name>> {};
struct move_to : seq<kw_to, must<state_name>,
                     sor<seq<indexed, sor<achieving_part, until_part, must<end_after_index>>>, achieving_part,
                         until_part, must<end_after_target>>> {};
struct straight_to : seq<kw_to> {};       // for the message
struct steps_keyword : seq<kw_steps> {};  // for the message
struct steps : seq<kw_in, must<expression>, must<steps_keyword>> {};
struct move_straight : seq<kw_straight, must<straight_to>, must<state_name>,
                           sor<seq<steps, sor<achieving_part, until_part, must<end_after_steps>>>,
                               achieving_part, until_part, must<end_after_straight>>> {};
struct move_by : seq<kw_by, must<vector>, sor<until_part, must<end_after_by>>> {};
struct move_form : sor<move_to, achieving_part, move_by, move_straight> {};
struct move_statement : seq<kw_move, must<actuator_name>, must<move_form>> {};

// `SEARCH act AROUND state IN SPIRAL|RASTER [REMEMBERING] WITHIN r [MM] STEP s [MM] FOR attribute OF sensor
// {, attribute OF sensor} [UNTIL test]` (language.md, *SEARCH*).
struct search_around : seq<kw_around> {};  // for the message
struct search_in : seq<kw_in> {};          // for the message
struct search_spiral : seq<kw_spiral> {};
struct search_raster : seq<kw_raster> {};
struct search_pattern : sor<search_spiral, search_raster> {};
struct search_remembering : seq<kw_remembering> {};  // docs/language.md, *SEARCH*: where it was found first
struct search_within : seq<kw_within> {};            // for the message
struct search_bound : seq<expression> {};            // for the message
struct search_step_word : seq<kw_step> {};           // for the message
struct search_step : seq<expression> {};             // for the message
struct search_for : seq<kw_for> {};                  // for the message
struct searched_attribute : seq<attribute_name, must<kw_of>, must<sensor_name>> {};
struct searched_first : seq<searched_attribute> {};  // for the message
struct searched_next : seq<searched_attribute> {};   // for the message
struct end_after_search : seq<statement_end> {};     // for the message
struct search_statement
    : seq<kw_search, must<actuator_name>, must<search_around>, must<state_name>, must<search_in>,
          must<search_pattern>, opt<search_remembering>, must<search_within>, must<search_bound>, opt<kw_mm>,
          must<search_step_word>, must<search_step>, opt<kw_mm>, must<search_for>, must<searched_first>,
          star<comma, must<searched_next>>, sor<until_part, must<end_after_search>>> {};

struct end_indexing_statement : seq<kw_indexing, must<state_name>, must<end_of_statement>> {};

// `attribute OF sensor AND expr {, attribute OF sensor AND expr}`: several attributes of one
// sensor, one reading (language.md, *FEED-FORWARD*).
struct feed_forward_and : seq<kw_and, continuation> {};  // for the message
struct feed_forward_to : seq<kw_to> {};                  // for the message
struct feed_forward_next : seq<attribute_name> {};       // for the message
struct feed_forward_component
    : seq<must<kw_of>, must<sensor_name>, must<feed_forward_and>, must<expression>> {};
struct feed_forward_statement
    : seq<kw_feed_forward, must<kw_error>, must<kw_between>, must<attribute_name>, feed_forward_component,
          star<comma, must<feed_forward_next>, feed_forward_component>, must<feed_forward_to>,
          must<state_name>, opt<confidence_clause>, must<end_of_statement>> {};

// --- Low-level motion and state arithmetic ------------------------------------------------------

struct shift_statement : seq<kw_shift, must<state_name>, must<kw_by>, must<vector>, must<end_of_statement>> {
};
struct index_statement
    : seq<kw_index, must<state_name>, must<kw_by>, must<index_name>, must<end_of_statement>> {};
struct speed_to : seq<kw_to> {  // for the message
  static constexpr std::string_view word = "TO";
};
struct set_speed : seq<kw_speed, must<kw_of>, must<actuator_name>, must<speed_to>, must<expression>,
                       must<end_of_statement>> {};
struct set_acceleration : seq<kw_acceleration, must<kw_of>, must<actuator_name>, must<speed_to>,
                              must<expression>, must<end_of_statement>> {};
// `SET valve OF gripper TO ON` (language.md, *Digital I/O*).
struct level_on : seq<kw_on> {};
struct level_off : seq<kw_off> {};
struct io_level : sor<level_on, level_off> {};
struct output_to : seq<kw_to> {};  // for the message
struct set_output : seq<channel_name, kw_of, must<io_device_name>, must<output_to>, must<io_level>,
                        must<end_of_statement>> {};
struct set_what : sor<set_speed, set_acceleration, set_output> {};
struct set_statement : seq<kw_set, must<set_what>> {};
// `SENSOR edge OFF`, `SENSOR edge ON` (language.md, *Switching a sensor off and on*).
struct sensor_switch_statement : seq<kw_sensor, must<sensor_name>, must<io_level>, must<end_of_statement>> {};
struct initialize_statement : seq<kw_initialize, must<actuator_name>, must<end_of_statement>> {};
struct halt_statement : seq<kw_halt, must<actuator_name>, must<end_of_statement>> {};
struct emergency_statement : seq<kw_emergency, must<kw_stop>, must<actuator_name>, must<end_of_statement>> {};

// --- Values and output --------------------------------------------------------------------------

struct let_equals : seq<one<'='>, blanks> {};  // for the message
struct let_variable : seq<variable_name> {};   // its action remembers the variable (ast.hpp, Program)
struct let_statement
    : seq<kw_let, must<let_variable>, must<let_equals>, must<expression>, must<end_of_statement>> {};
// `LOCAL variable = value`: a LET whose variable is the task's own (language.md, *TASK*).
struct local_statement
    : seq<kw_local, must<let_variable>, must<let_equals>, must<expression>, must<end_of_statement>> {};

struct print_string : seq<string_token> {};
struct print_decimals_count : seq<expression> {};  // for the message
struct print_decimals_word : seq<kw_decimals> {};  // for the message
struct print_width_count : seq<expression> {};     // for the message
struct print_decimals : seq<kw_with, must<print_decimals_count>, must<print_decimals_word>> {};
struct print_width : seq<kw_width, must<print_width_count>> {};
struct print_format : sor<seq<print_decimals, opt<print_width>>, print_width> {};
struct print_expression : seq<expression, opt<print_format>> {};
struct fault_message_item : seq<kw_fault, kw_message> {};  // in an ON handler (language.md, *TRY*)
struct fault_kind_item : seq<kw_fault, kw_kind> {};
struct print_item : sor<print_string, fault_message_item, fault_kind_item, print_expression> {};
struct print_statement
    : seq<kw_print, must<print_item>, star<comma, must<print_item>>, must<end_of_statement>> {};

// `PERFORM place(1, 2)` and `TASK place(row, col)` (language.md, *TASK*).
struct list_open : seq<one<'('>, continuation> {};
struct argument_first : seq<expression> {};
struct argument_next : seq<expression> {};
struct arguments_close : seq<close_paren> {};  // for the message
struct perform_arguments
    : seq<list_open, must<argument_first>, star<comma, must<argument_next>>, must<arguments_close>> {};
struct perform_statement : seq<kw_perform, must<task_name>, opt<perform_arguments>, must<end_of_statement>> {
};
struct retry_count : seq<expression> {};  // for the message
struct times_keyword : seq<kw_times> {};  // for the message
struct retry_statement : seq<kw_retry, must<kw_at>, must<kw_most>, must<retry_count>, must<times_keyword>,
                             must<end_of_statement>> {};
struct raise_statement : seq<kw_raise, must<end_of_statement>> {};
struct abort_message : seq<string_token> {};
struct abort_statement : seq<kw_abort, must<abort_message>, must<end_of_statement>> {};
struct wait_seconds : seq<kw_seconds> {};  // for the message
// `WAIT FOR present OF partswitch [IS ON|OFF] WITHIN 2 SECONDS` (language.md, *Digital I/O*).
struct wait_level : seq<kw_is, must<io_level>> {};
struct wait_within : seq<kw_within> {};  // for the message
struct wait_for_input : seq<kw_for, must<channel_name>, must<kw_of>, must<io_device_name>, opt<wait_level>,
                            must<wait_within>, must<expression>, must<wait_seconds>, must<end_of_statement>> {
};
struct wait_time : seq<must<expression>, must<wait_seconds>, must<end_of_statement>> {};
struct wait_statement : seq<kw_wait, sor<wait_for_input, wait_time>> {};

// --- Simulation statements ----------------------------------------------------------------------

struct end_after_vector : seq<statement_end> {};        // for the message
struct end_after_system_noise : seq<statement_end> {};  // for the message
struct simulate_measurement : seq<kw_measurement, must<kw_noise>, must<kw_of>, must<sensor_name>, must<kw_as>,
                                  must<vector>, must<end_after_vector>> {};
struct simulate_mean : seq<kw_with, must<kw_mean>, must<vector>> {};
struct simulate_system : seq<kw_system, must<kw_noise>, must<kw_at>, must<state_name>, must<kw_as>,
                             must<vector>, opt<simulate_mean>, must<end_after_system_noise>> {};
struct simulate_actuator : seq<kw_actuator, must<kw_noise>, must<kw_of>, must<actuator_name>, must<kw_as>,
                               must<vector>, must<end_after_vector>> {};
struct simulate_offset
    : seq<kw_offset, must<kw_of>, must<state_name>, must<kw_as>, must<vector>, must<end_after_vector>> {};
struct simulate_failure : seq<kw_failure, must<kw_of>, must<sensor_name>, must<end_of_statement>> {};
struct simulate_recovery : seq<kw_recovery, must<kw_of>, must<sensor_name>, must<end_of_statement>> {};
struct simulate_contact : seq<kw_contact, must<kw_of>, must<attribute_name>, must<kw_of>, must<sensor_name>,
                              must<kw_at>, must<state_name>, must<end_of_statement>> {};
struct simulate_after : seq<kw_after, must<expression>, must<wait_seconds>> {};
struct simulate_input : seq<kw_input, must<channel_name>, must<kw_of>, must<io_device_name>, must<kw_as>,
                            must<io_level>, opt<simulate_after>, must<end_of_statement>> {};
struct simulate_what : sor<simulate_measurement, simulate_system, simulate_actuator, simulate_offset,
                           simulate_failure, simulate_recovery, simulate_contact, simulate_input> {};
struct simulate_statement : seq<kw_simulate, must<simulate_what>> {};

// --- Blocks -------------------------------------------------------------------------------------

struct statement;

// Skips the rest of a statement that has a syntax error: to the end of its line and of the lines
// it continues on (after a trailing `,`, `(` or AND). In a block it stops before a closer on the
// same line, so `IF c THEN PRINT ) END IF` still closes its IF. Fails rather than match nothing.
template <bool InBlock>
struct skip_statement {
  using rule_t = skip_statement;
  using subs_t = empty_list;
  template <typename ParseInput>
  static bool match(ParseInput& in);
};

// Skips the rest of a block header that has a syntax error (to the end of the line, or to a closer
// on it); may match nothing. Its action marks the statement as broken so it is left out.
struct skip_header {
  using rule_t = skip_header;
  using subs_t = empty_list;
  template <typename ParseInput>
  static bool match(ParseInput& in);
};

// A block header that recovers from its own syntax errors, so that the block's statements and
// its END are still read in place (an error in `IF x > THEN` is one error, not three).
template <typename Head>
struct header : sor<try_catch_type<syntax_error, Head>, skip_header> {};
struct after_header : opt<end_of_line> {};

// `sor< try_catch< must<statement> >, skip >`: the recover pattern of PEGTL's examples.
struct block_statement : sor<try_catch_type<syntax_error, must<statement>>, skip_statement<true>> {};
struct top_statement : sor<try_catch_type<syntax_error, must<statement>>, skip_statement<false>> {};

struct body_item : sor<blank_line, seq<blanks, not_at<closer>, not_at<opt<comment>, eof>, block_statement>> {
};
struct body : star<body_item> {};  // counted against max_block_depth by the control

// A block's closer, or an error (that throws nothing) when it is missing: `IF` at 3:1 has no `END IF`.
template <typename Closer>
struct missing : success {};
// `ENDIF` for `END IF`: reported by its action, then read as the closer.
template <typename Closer>
struct joined_end : seq<typename Closer::joined> {};
template <typename Closer>
struct block_end : seq<blanks, sor<Closer, joined_end<Closer>, missing<Closer>>> {};

// Skips what follows a block's closer on its line when it is not the end of the statement (to the
// end of the line or to a closer on it); its action marks where the block ends.
struct skip_after_closer {
  using rule_t = skip_after_closer;
  using subs_t = empty_list;
  template <typename ParseInput>
  static bool match(ParseInput& in);
};

// The end of a block statement recovers in place, as its header does: an error thrown out of the
// block would be recovered from at the block's first line, and its body read again from the
// second, once for each enclosing block (2^depth errors). The block is kept; only `END FOR x`'s
// `x` is wrong.
struct block_statement_end : sor<try_catch_type<syntax_error, must<end_of_statement>>, skip_after_closer> {};

// `WHILE n < 3 DO`, `FOR i FROM 1 TO 3 DO`: its action says that SLP has no `DO`; the block is read
// on as if it were not there.
struct kw_do : keyword<TAO_PEGTL_ISTRING("do")> {};
struct stray_do : seq<kw_do, at<sor<end_of_line, closer>>> {};

struct then_keyword : seq<kw_then> {};  // for the message
struct if_head : seq<must<test>, must<then_keyword>> {};
struct if_branch : seq<header<if_head>, after_header, body> {};
struct else_if_branch : seq<blanks, kw_else, kw_if, if_branch> {};
struct else_branch : seq<blanks, kw_else, after_header, body> {};
struct if_statement
    : seq<kw_if, if_branch, star<else_if_branch>, opt<else_branch>, block_end<end_if>, block_statement_end> {
};

struct repeat_head : seq<must<expression>, must<times_keyword>> {};
struct repeat_statement
    : seq<kw_repeat, header<repeat_head>, after_header, body, block_end<end_repeat>, block_statement_end> {};

struct for_step : seq<kw_step, must<expression>> {};
struct for_to : seq<kw_to> {};                                 // for the message
struct for_variable : seq<not_at<kw_from>, variable_name> {};  // `FOR FROM 1 ...` lacks the variable
struct for_do : seq<stray_do> {};
struct for_head : seq<must<for_variable>, must<kw_from>, must<expression>, must<for_to>, must<expression>,
                      opt<for_step>, opt<for_do>> {};
struct for_statement
    : seq<kw_for, header<for_head>, after_header, body, block_end<end_for>, block_statement_end> {};

struct while_do : seq<stray_do> {};
struct while_head : seq<must<test>, opt<while_do>> {};
struct while_statement
    : seq<kw_while, header<while_head>, after_header, body, block_end<end_while>, block_statement_end> {};

struct parameter_first : seq<variable_name> {};
struct parameter_next : seq<variable_name> {};
struct parameters_close : seq<close_paren> {};  // for the message
struct task_parameters
    : seq<list_open, must<parameter_first>, star<comma, must<parameter_next>>, must<parameters_close>> {};
struct task_head : seq<must<task_name>, opt<task_parameters>> {};
struct task_statement
    : seq<kw_task, header<task_head>, after_header, body, block_end<end_task>, block_statement_end> {};

// `TRY ... ON kind {, kind} ... END TRY` (language.md, *TRY*).
struct try_line_end : seq<at<statement_end>> {};  // for the message
struct try_head : seq<must<try_line_end>> {};
struct fault_servo : seq<kw_servo> {};
struct fault_reading : seq<kw_reading> {};
struct fault_conflict : seq<kw_conflict> {};
struct fault_device : seq<kw_device> {};
struct fault_guard : seq<kw_guard> {};
struct fault_safety : seq<kw_safety> {};
struct fault_search : seq<kw_search> {};
struct fault_timeout : seq<kw_timeout> {};
struct fault_any : seq<kw_any> {};
struct fault_kind : sor<fault_servo, fault_reading, fault_conflict, fault_device, fault_guard, fault_safety,
                        fault_search, fault_timeout, fault_any> {};
struct fault_kind_first : seq<fault_kind> {};    // for the message
struct fault_kind_next : seq<fault_kind> {};     // for the message
struct on_line_end : seq<at<statement_end>> {};  // for the message
struct on_head : seq<must<fault_kind_first>, star<comma, must<fault_kind_next>>, must<on_line_end>> {};
struct on_branch : seq<blanks, kw_on, header<on_head>, after_header, body> {};
struct try_statement : seq<kw_try, header<try_head>, after_header, body, star<on_branch>, block_end<end_try>,
                           block_statement_end> {};

// `SAFETY WHEN test ... END SAFETY` (language.md, *SAFETY*).
struct safety_head : seq<must<kw_when>, must<test>> {};
struct safety_statement
    : seq<kw_safety, header<safety_head>, after_header, body, block_end<end_safety>, block_statement_end> {};

// A closer with no block to close, at the top level; its action reports it.
template <typename Keyword>
struct stray_end : seq<Keyword> {};
struct end_what : sor<end_indexing_statement, stray_end<kw_if>, stray_end<kw_repeat>, stray_end<kw_for>,
                      stray_end<kw_while>, stray_end<kw_task>, stray_end<kw_try>, stray_end<kw_safety>> {};
struct end_statement : seq<kw_end, must<end_what>> {};
struct stray_else : seq<kw_else> {};
struct stray_on : seq<kw_on> {};

namespace detail {
template <typename List>
struct first_rule;
template <typename First, typename... Rest>
struct first_rule<type_list<First, Rest...>> {
  using type = First;
};
template <typename Statement>
inline constexpr char first_letter = first_rule<typename Statement::subs_t>::type::spelling.front();
}  // namespace detail

// `sor<Statements...>`, trying only the statements whose keyword begins with the next character:
// the same outcome, since every statement begins with its keyword and a keyword that does not
// match reads nothing and reports nothing, without trying two dozen keywords per statement.
template <typename... Statements>
struct sor_by_first_letter {
  using rule_t = sor_by_first_letter;
  using subs_t = type_list<Statements...>;

  template <apply_mode A, rewind_mode M, template <typename...> class Action,
            template <typename...> class Control, typename ParseInput, typename... States>
  [[nodiscard]] static bool match(ParseInput& in, States&&... st) {
    if (in.empty()) return false;
    const char c = in.peek_char();
    const char letter = c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
    return ((letter == detail::first_letter<Statements> &&
             Control<Statements>::template match<A, rewind_mode::required, Action, Control>(in, st...)) ||
            ...);
  }
};

struct statement
    : sor_by_first_letter<
          move_statement, let_statement, local_statement, print_statement, if_statement, for_statement,
          repeat_statement, while_statement, feed_forward_statement, wait_statement, perform_statement,
          task_statement, teach_statement, define_statement, shift_statement, index_statement, set_statement,
          initialize_statement, halt_statement, emergency_statement, abort_statement, simulate_statement,
          use_statement, end_statement, stray_else, try_statement, safety_statement, retry_statement,
          raise_statement, stray_on, search_statement, sensor_switch_statement> {};

struct program_item : sor<blank_line, seq<blanks, not_at<opt<comment>, eof>, top_statement>> {};
struct program : seq<star<program_item>, end_of_file> {};

// A lone expression filling its whole source, such as a size function `error / 10` (files.md).
struct expression_end : seq<end_of_file> {};  // for the message
struct lone_expression : seq<blanks, must<expression>, must<expression_end>> {};

// --- The skipping rules -------------------------------------------------------------------------

namespace detail {

inline bool is_name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

inline bool word_is(const char* p, const char* end, std::string_view lower) {
  if (static_cast<std::size_t>(end - p) < lower.size()) return false;
  for (std::size_t i = 0; i < lower.size(); ++i) {
    const char c = p[i];
    if (fold_letter(c) != lower[i]) return false;
  }
  const char* after = p + lower.size();
  return after == end || !(is_name_char(*after) || *after == '-' || *after == '.');
}

// Whether a block closer (`END IF`, ..., `ELSE`) starts at `p`.
inline bool closer_at(const char* p, const char* end) {
  if (word_is(p, end, "else") || word_is(p, end, "on")) return true;
  for (const std::string_view word :
       {"endif", "endrepeat", "endfor", "endwhile", "endtask", "endtry", "endsafety"}) {
    if (word_is(p, end, word)) return true;
  }
  if (!word_is(p, end, "end")) return false;
  p += 3;
  while (p != end && (*p == ' ' || *p == '\t')) ++p;
  for (const std::string_view word : {"if", "repeat", "for", "while", "task", "try", "safety"}) {
    if (word_is(p, end, word)) return true;
  }
  return false;
}

// The end of the statement that starts at `p`: past its line break and the lines it continues on
// (unless `one_line`), or (in a block) at a closer that follows a blank on the same line.
inline const char* skip_end(const char* p, const char* end, bool in_block, bool one_line = false) {
  char last = 0;                    // the last character outside blanks and comments on this line
  const char* last_word = nullptr;  // where the last word of this line starts
  while (p != end) {
    const char c = *p;
    if (c == '\n') {
      const bool continued =
          !one_line && (last == ',' || last == '(' || (last_word && word_is(last_word, end, "and")));
      ++p;
      if (!continued) return p;
      last = 0;
      last_word = nullptr;
      continue;
    }
    if (c == '#') {
      while (p != end && *p != '\n') ++p;
      continue;
    }
    if (c == '"') {  // a string: a `#` or a closer inside it is text
      ++p;
      while (p != end && *p != '"' && *p != '\n') p += (*p == '\\' && p + 1 != end && p[1] != '\n') ? 2 : 1;
      if (p != end && *p == '"') ++p;
      last = '"';
      last_word = nullptr;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++p;
      if (in_block && p != end && closer_at(p, end)) return p;
      continue;
    }
    if (is_name_char(c)) {
      last_word = p;
      while (p != end &&
             (is_name_char(*p) || ((*p == '-' || *p == '.') && p + 1 != end && is_name_char(p[1]))))
        ++p;
      last = 'a';
      continue;
    }
    last = c;
    last_word = nullptr;
    ++p;
  }
  return p;
}

}  // namespace detail

template <bool InBlock>
template <typename ParseInput>
bool skip_statement<InBlock>::match(ParseInput& in) {
  const char* const end = detail::skip_end(in.current(), in.end(), InBlock);
  if (end == in.current()) return false;
  in.bump(static_cast<std::size_t>(end - in.current()));
  return true;
}

template <typename ParseInput>
bool skip_header::match(ParseInput& in) {
  in.bump(static_cast<std::size_t>(detail::skip_end(in.current(), in.end(), true) - in.current()));
  return true;
}

template <typename ParseInput>
bool skip_after_closer::match(ParseInput& in) {
  // Nothing follows a closer, so a trailing `,` continues no statement: `END FOR,` is one line.
  in.bump(static_cast<std::size_t>(detail::skip_end(in.current(), in.end(), true, true) - in.current()));
  return true;
}

}  // namespace slp::program_rules

namespace tao::pegtl {

template <typename Name, bool InBlock>
struct analyze_traits<Name, slp::program_rules::skip_statement<InBlock>> : analyze_any_traits<> {};
template <typename Name>
struct analyze_traits<Name, slp::program_rules::skip_header> : analyze_opt_traits<> {};
template <typename Name>
struct analyze_traits<Name, slp::program_rules::skip_after_closer> : analyze_opt_traits<> {};
template <typename Name, typename... Statements>
struct analyze_traits<Name, slp::program_rules::sor_by_first_letter<Statements...>>
    : analyze_any_traits<Statements...> {};

}  // namespace tao::pegtl
