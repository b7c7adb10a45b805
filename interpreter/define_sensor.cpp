// `slp define sensor` (docs/commands.md): the dialogue that writes a sensor file.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <charconv>
#include <functional>

#include "interpreter/define_command.hpp"
#include "interpreter/define_drafts.hpp"
#include "names/names.hpp"

namespace slp {

namespace fs = std::filesystem;
using namespace drafts;

namespace {

// A sensor defined here has at most this many attributes (the example cells have one to three):
// each is a few questions, and a count typed by mistake (`2000`) should not start thousands.
constexpr unsigned long long most_attributes = 100;

struct AttributeDraft {
  std::string name;
  std::string translation = "(0, 0, 0)";
  std::string rotation_axis = "(0, 0, 0)";
  std::string size;   // empty: the sensor's
  std::string range;  // `LOW to HIGH`; empty: any reading
  std::string met;    // empty: 0
  std::string free;   // what it reads in free space; empty: as centred on its part
};

struct SensorDraft {
  std::string name = "sensor";
  std::string address = "0";
  std::string activation = "0";
  std::string count;  // as answered; empty: the number of attributes
  std::vector<AttributeDraft> attributes;
  std::string noise = "(0, 0, 0, 0, 0, 0)";
  std::string size;  // empty: none

  std::string count_text() const { return count.empty() ? std::to_string(attributes.size()) : count; }
  std::string extension_lines() const {
    std::string text;
    if (!size.empty()) text += fmt::format("size {}\n", size);
    for (const AttributeDraft& a : attributes) {
      if (!a.size.empty()) text += fmt::format("size {}: {}\n", a.name, a.size);
    }
    for (const AttributeDraft& a : attributes) {
      if (!a.range.empty()) text += fmt::format("range {}: {}\n", a.name, a.range);
    }
    for (const AttributeDraft& a : attributes) {
      if (!a.met.empty()) text += fmt::format("met {}: {}\n", a.name, a.met);
    }
    for (const AttributeDraft& a : attributes) {
      if (!a.free.empty()) text += fmt::format("free {}: {}\n", a.name, a.free);
    }
    return text;
  }
  std::string corrections() const {
    std::string text;
    for (const AttributeDraft& a : attributes)
      text += fmt::format("{}, {}\n", a.translation, a.rotation_axis);
    return text;
  }
  std::string file() const {
    std::vector<std::string> names;
    for (const AttributeDraft& a : attributes) names.push_back(a.name);
    return fmt::format("{}, {}, {}, {}\n{}\n{}{}\n{}", name, address, activation, count_text(),
                       fmt::join(names, ", "), corrections(), noise, extension_lines());
  }
  std::string installed() const {
    std::string names;
    for (const AttributeDraft& a : attributes) names += a.name + "\n";
    return fmt::format("1\n{}\ndynamic\n{} {} {}\n{}{}{}\n{}0\n", name, address, activation, count_text(),
                       names, corrections(), noise, extension_lines());
  }
  std::optional<std::string> error() const {
    if (auto e = sensor_file_error(file())) return e;
    return installed_task_error(installed());
  }
};

// A stand-in attribute name no answer has taken.
std::string stand_in_name(const SensorDraft& draft, std::size_t index) {
  std::string name = fmt::format("attribute-{}", index + 1);
  for (;;) {
    const bool taken = std::any_of(draft.attributes.begin(), draft.attributes.end(),
                                   [&](const AttributeDraft& a) { return same_name(a.name, name); });
    if (!taken) return name;
    name += "x";
  }
}

// The attributes from `first` on get stand-in names again, none clashing with an answer.
void renew_stand_ins(SensorDraft& draft, std::size_t first) {
  for (std::size_t j = first; j < draft.attributes.size(); ++j) {
    draft.attributes[j].name.clear();
    draft.attributes[j].name = stand_in_name(draft, j);
  }
}

// The sensor's dialogue, one step a part of the file: the sensor itself, its attributes, their
// corrections, its noise, its extension lines. Every answer is checked on a copy of the draft with
// the answer in place (the answers so far read as the file would be).
class SensorDialogue {
 public:
  SensorDialogue(Dialogue& dialogue, const DefineOptions& options) : dialogue_(dialogue), options_(options) {}

  std::string run() {
    ask_sensor();
    ask_attribute_names();
    for (std::size_t i = 0; i < draft_.attributes.size(); ++i) ask_correction(i);
    draft_.noise = ask_vector(
        fmt::format("the measurement noise variance of `{}` (x y z o a t, sensor frame)", draft_.name),
        vector([](SensorDraft& d) -> std::string& { return d.noise; }));
    if (dialogue_.confirm(
            {fmt::format("extension lines for `{}` (size functions, reading ranges, met bands, free-space "
                         "readings)?",
                         draft_.name),
             "n",
             {}})) {
      ask_extension_lines();
    }
    if (auto e = draft_.error()) throw DefineError(fmt::format("the sensor is not valid: {}", *e), 1);
    const fs::path path = target_of(options_, draft_.name, "sen");
    dialogue_.finish();
    write_definition(path, draft_.file());
    return path.string();
  }

 private:
  using Set = std::function<void(SensorDraft&, const std::string&)>;
  using Slot = std::function<std::string&(SensorDraft&)>;

  // The answer set on a copy of the draft: the error the file would then have.
  AnswerCheck check(const Set& set) const {
    return [this, set](const std::string& answer) -> std::optional<std::string> {
      SensorDraft trial = draft_;
      set(trial, answer);
      return trial.error();
    };
  }
  // One item of the file, `member` of the draft.
  AnswerCheck item(std::string SensorDraft::*member, std::string_view what) const {
    return [this, member, what](const std::string& answer) -> std::optional<std::string> {
      if (auto e = one_item(answer, what)) return e;
      return check([member](SensorDraft& d, const std::string& a) { d.*member = a; })(answer);
    };
  }
  // A vector of the file, at `slot` of the draft.
  AnswerCheck vector(const Slot& slot) const {
    return [this, slot](const std::string& answer) -> std::optional<std::string> {
      const VectorAnswer v = vector_answer(answer);
      if (v.error) return v.error;
      return check([slot, text = v.text()](SensorDraft& d, const std::string&) { slot(d) = text; })(answer);
    };
  }
  // A direction or an axis: `0 0 0` has none (the file would read it as no correction at all).
  AnswerCheck unit(const Slot& slot) const {
    return [checked = vector(slot)](const std::string& answer) -> std::optional<std::string> {
      if (auto e = checked(answer)) return e;
      const VectorAnswer v = vector_answer(answer);
      if (std::any_of(v.items.begin(), v.items.end(),
                      [](const std::string& i) { return number_of(i) != 0.0; }))
        return std::nullopt;
      return fmt::format(
          "`{}` has no direction: a unit vector has length 1 (for no correction answer `n` "
          "to the correction)",
          answer);
    };
  }
  // A vector asked for (no default), as the file writes it: `(x, y, z)`.
  std::string ask_vector(const std::string& question, const AnswerCheck& checked) {
    return vector_answer(dialogue_.ask({question, {}, {}}, checked)).text();
  }
  // An extension line's value, at `slot` of the draft.
  AnswerCheck line(const Slot& slot) const {
    return [this, slot](const std::string& answer) -> std::optional<std::string> {
      if (answer.find('#') != std::string::npos)
        return fmt::format("an answer has no comment (`#`): `{}`", answer);
      return check([slot](SensorDraft& d, const std::string& a) { slot(d) = a; })(answer);
    };
  }

  // The name, the bus address, the activation number and the number of attributes.
  void ask_sensor() {
    draft_.name = dialogue_.ask({"the sensor's name", {}, {}},
                                [&](const std::string& answer) -> std::optional<std::string> {
                                  if (auto e = name_error(answer, "the name of a sensor")) return e;
                                  if (auto e = item(&SensorDraft::name, "a single name")(answer)) return e;
                                  return taken_file(options_, target_of(options_, answer, "sen"));
                                });
    const std::string n = draft_.name;
    draft_.address = dialogue_.ask({fmt::format("the bus address of `{}` (0-255)", n), {}, {}},
                                   item(&SensorDraft::address, "a single whole number"));
    draft_.activation = dialogue_.ask({fmt::format("the activation number of `{}`", n), {}, {}},
                                      item(&SensorDraft::activation, "a single whole number"));
    const std::string count = dialogue_.ask(
        {fmt::format("the number of attributes of `{}`", n), "1", {}},
        [&](const std::string& answer) -> std::optional<std::string> {
          if (auto e = one_item(answer, "a single whole number")) return e;
          unsigned long long value = 0;
          const auto [end, error] = std::from_chars(answer.data(), answer.data() + answer.size(), value);
          if (error != std::errc() || end != answer.data() + answer.size()) {
            SensorDraft trial = draft_;
            trial.count = answer;
            if (auto e = sensor_file_error(trial.file())) return e;
            return fmt::format("expected a whole number, found `{}`", answer);
          }
          if (value == 0) return std::string("a sensor reads at least 1 attribute, not 0");
          if (value > most_attributes) {
            return fmt::format("a sensor defined here has at most {} attributes, not {}", most_attributes,
                               answer);
          }
          return std::nullopt;
        });
    const std::size_t attributes = std::stoul(count);
    draft_.count = count;
    for (std::size_t i = 0; i < attributes; ++i)
      draft_.attributes.push_back(
          AttributeDraft{stand_in_name(draft_, i), "(0, 0, 0)", "(0, 0, 0)", "", "", "", ""});
  }

  // The attributes' names, each in place of its stand-in.
  void ask_attribute_names() {
    const std::string n = draft_.name;
    for (std::size_t i = 0; i < draft_.attributes.size(); ++i) {
      draft_.attributes[i].name =
          dialogue_.ask({fmt::format("the name of attribute {} of `{}`", i + 1, n), {}, {}},
                        [&, i](const std::string& answer) -> std::optional<std::string> {
                          if (auto e = name_error(answer, "the name of an attribute")) return e;
                          SensorDraft trial = draft_;
                          // The stand-ins after this one must not clash with it.
                          trial.attributes[i].name = answer;
                          renew_stand_ins(trial, i + 1);
                          return trial.error();
                        });
      renew_stand_ins(draft_, i + 1);
    }
  }

  // Attribute i's correction: a translation, a rotation, a rotation about a shifted origin, none.
  void ask_correction(std::size_t i) {
    const std::string a = draft_.attributes[i].name;
    const std::string kind = dialogue_.choose(
        {fmt::format("the correction of `{}`: a translation (t), a rotation (r), a rotation about a shifted "
                     "origin (s) or none (n)",
                     a),
         "t",
         {}},
        {"t", "r", "s", "n"});
    const auto translation = [i](SensorDraft& d) -> std::string& { return d.attributes[i].translation; };
    const auto axis = [i](SensorDraft& d) -> std::string& { return d.attributes[i].rotation_axis; };
    if (kind == "t") {
      draft_.attributes[i].translation = ask_vector(
          fmt::format("the direction of `{}`'s translation (x y z, a unit vector, sensor frame)", a),
          unit(translation));
    } else if (kind == "r" || kind == "s") {
      draft_.attributes[i].rotation_axis = ask_vector(
          fmt::format("the axis of `{}`'s rotation (x y z, a unit vector, sensor frame)", a), unit(axis));
      if (kind == "s") {
        draft_.attributes[i].translation =
            ask_vector(fmt::format("a point on the axis of `{}`'s rotation (x y z, mm, sensor frame)", a),
                       vector(translation));
      }
    }
  }

  // The size functions, reading ranges, met bands and free-space readings.
  void ask_extension_lines() {
    draft_.size = dialogue_.ask(
        {fmt::format("the size function of every attribute of `{}` (an expression in `error`)", draft_.name),
         "", "none"},
        line([](SensorDraft& d) -> std::string& { return d.size; }));
    for (std::size_t i = 0; i < draft_.attributes.size(); ++i) {
      const std::string a = draft_.attributes[i].name;
      draft_.attributes[i].size = dialogue_.ask(
          {fmt::format("the size function of `{}`", a), "", draft_.size.empty() ? "none" : "the sensor's"},
          line([i](SensorDraft& d) -> std::string& { return d.attributes[i].size; }));
      draft_.attributes[i].range = dialogue_.ask(
          {fmt::format("the permitted reading range of `{}` (LOW to HIGH)", a), "", "any reading"},
          line([i](SensorDraft& d) -> std::string& { return d.attributes[i].range; }));
      draft_.attributes[i].met = dialogue_.ask(
          {fmt::format("the band within which `{}` counts as met (sensor units)", a), "", "0"},
          [&, i](const std::string& answer) -> std::optional<std::string> {
            if (auto e = one_item(answer, "a single number")) return e;
            return check([i](SensorDraft& d, const std::string& v) { d.attributes[i].met = v; })(answer);
          });
      // docs/simulation.md, *Readings*: a force sensor touching nothing reads 0, not the middle
      // of its range as a sensor centred on its part does.
      draft_.attributes[i].free = dialogue_.ask(
          {fmt::format("what `{}` reads in free space, away from its part (a force sensor touching "
                       "nothing)",
                       a),
           "", draft_.attributes[i].range.empty() ? "0, as on its part" : "the middle of its range"},
          [&, i](const std::string& answer) -> std::optional<std::string> {
            if (auto e = one_item(answer, "a single number")) return e;
            return check([i](SensorDraft& d, const std::string& v) { d.attributes[i].free = v; })(answer);
          });
    }
  }

  Dialogue& dialogue_;
  const DefineOptions& options_;
  SensorDraft draft_;
};

}  // namespace

std::string define_sensor(Dialogue& dialogue, const DefineOptions& options) {
  return SensorDialogue(dialogue, options).run();
}

}  // namespace slp
