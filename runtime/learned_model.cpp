#include "runtime/learned_model.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "names/names.hpp"
#include "runtime/file_system.hpp"

namespace slp {
namespace {

// ---- Fingerprints

// FNV-1a, 64 bits: small, fixed by definition, the same on every build.
class Fnv1a {
 public:
  void add(std::string_view text) {
    for (const unsigned char c : text) {
      hash_ ^= c;
      hash_ *= 0x100000001b3ULL;
    }
    hash_ ^= 0xff;  // a separator no text byte of a name can fake
    hash_ *= 0x100000001b3ULL;
  }
  void add(double value) { add(std::string_view(fmt::format("{}", value))); }
  void add(const Vector6& v) {
    for (int i = 0; i < 6; ++i) add(v[i]);
  }
  void add(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) add(v[i]);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

template <class T>
std::vector<const T*> sorted_by_key(const NamedTable<T>& table) {
  std::vector<const T*> items;
  for (const T& item : table) items.push_back(&item);
  std::sort(items.begin(), items.end(),
            [](const T* a, const T* b) { return fold_case(a->name()) < fold_case(b->name()); });
  return items;
}

// ---- Text

std::string numbers(const Vector6& v) {
  return fmt::format("{} {} {} {} {} {}", v[0], v[1], v[2], v[3], v[4], v[5]);
}

// A format-2 pair line ends in `history` and the removed history estimator's statistics: 20
// six-vectors (cycles and squares of 8 groups, 1/N, within-cycle squares, readings, X).
constexpr int format_2_history_vectors = 20;

// A word as a message quotes it: cut after 40 bytes (a damaged file may hold one of megabytes).
std::string shown(std::string_view word) {
  return word.size() <= 40 ? std::string(word) : fmt::format("{}...", word.substr(0, 40));
}

class LineParser {
 public:
  LineParser(std::string_view source, int line, std::string_view text) : source_(source), line_(line) {
    std::size_t i = 0;
    while (i < text.size()) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r')) ++i;
      const std::size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '\r') ++i;
      if (i > start) tokens_.push_back(text.substr(start, i - start));
    }
  }

  bool empty() const { return tokens_.empty(); }
  bool done() const { return next_ == tokens_.size(); }

  std::string_view word(std::string_view what) {
    if (done()) fail(fmt::format("expected {} at the end of the line", what));
    return tokens_[next_++];
  }
  void keyword(std::string_view expected) {
    const std::string_view got = word(fmt::format("`{}`", expected));
    if (got != expected) fail(fmt::format("expected `{}`, found `{}`", expected, got));
  }
  // A number of the model: finite and within ±learned_model_limit (docs/model.md), and not negative
  // for a variance, a weight or a count of readings (`signed_value` false).
  double number(std::string_view what, bool signed_value = true, int component = -1) {
    const std::string_view text = word(what);
    const auto named = [&] {
      return component < 0
                 ? std::string(what)
                 : fmt::format("{} in {}", what, component_names[static_cast<std::size_t>(component)]);
    };
    double value = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    const bool whole_word = end == text.data() + text.size();
    if (whole_word && error == std::errc::result_out_of_range) {
      fail(fmt::format("{} is `{}`, out of the range of a number", named(), shown(text)));
    }
    if (error != std::errc() || !whole_word)
      fail(fmt::format("expected {} (a number), found `{}`", what, shown(text)));
    if (!std::isfinite(value)) fail(fmt::format("{} is `{}`, not a finite number", named(), shown(text)));
    if (std::abs(value) > learned_model_limit) {
      fail(fmt::format("{} is `{}`, beyond the limit of {:g} in magnitude", named(), shown(text),
                       learned_model_limit));
    }
    if (!signed_value && value < 0)
      fail(fmt::format("{} is `{}`; it cannot be negative", named(), shown(text)));
    return value;
  }
  // A count: a whole number from 0 to `maximum`.
  template <class T>
  T count(std::string_view what, T maximum) {
    const std::string_view text = word(what);
    T value{};
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (end != text.data() + text.size() ||
        (error != std::errc() && error != std::errc::result_out_of_range)) {
      fail(fmt::format("expected {} (a whole number), found `{}`", what, shown(text)));
    }
    if (error == std::errc::result_out_of_range || value < 0 || value > maximum) {
      fail(fmt::format("{} is `{}`, not a whole number from 0 to {}", what, shown(text), maximum));
    }
    return value;
  }
  int integer(std::string_view what) { return count<int>(what, learned_model_max_cycles); }
  std::uint64_t hex(std::string_view what) {
    const std::string_view text = word(what);
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, 16);
    if (error != std::errc() || end != text.data() + text.size()) {
      fail(fmt::format("expected {} (16 hexadecimal digits), found `{}`", what, text));
    }
    return value;
  }
  // A field of a learned-model line: its keyword, then its value.
  Vector6 six_after(std::string_view key, std::string_view what, bool signed_value = true) {
    keyword(key);
    return six(what, signed_value);
  }
  double number_after(std::string_view key, std::string_view what, bool signed_value = true) {
    keyword(key);
    return number(what, signed_value);
  }
  int integer_after(std::string_view key, std::string_view what) {
    keyword(key);
    return integer(what);
  }
  Vector6 six(std::string_view what, bool signed_value = true) {
    Vector6 v;
    for (int i = 0; i < 6; ++i) v[i] = number(what, signed_value, i);
    return v;
  }
  void end() {
    if (!done()) fail(fmt::format("unexpected `{}` at the end of the line", tokens_[next_]));
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw LearnedModelError(fmt::format("{}:{}: learned model: {}", source_, line_, message));
  }

 private:
  std::string_view source_;
  int line_;
  std::vector<std::string_view> tokens_;
  std::size_t next_ = 0;
};

std::string system_error_text() { return std::strerror(errno); }

}  // namespace

std::uint64_t fingerprint(const InstalledTask& task) {
  Fnv1a hash;
  hash.add("installed task");
  for (const Sensor* sensor : sorted_by_key(task.sensors())) {
    hash.add("sensor");
    hash.add(fold_case(sensor->name()));
    hash.add(to_string(sensor->mounting()));
    hash.add(static_cast<double>(sensor->address()));
    hash.add(static_cast<double>(sensor->activation()));
    for (const Attribute& attribute : sensor->attributes()) {
      hash.add(fold_case(attribute.name));
      hash.add(attribute.correction.p);
      hash.add(attribute.correction.q);
      if (attribute.range) {
        hash.add(attribute.range->low);
        hash.add(attribute.range->high);
      } else {
        hash.add("no range");
      }
      hash.add(attribute.met_band);
      if (attribute.mask) {  // a masked correction is another channel (none: as before the masks)
        hash.add("mask");
        hash.add(*attribute.mask);
      }
    }
    hash.add(sensor->noise());
  }
  for (const Actuator* actuator : sorted_by_key(task.actuators())) {
    hash.add("actuator");
    hash.add(fold_case(actuator->name()));
    hash.add(static_cast<double>(actuator->address()));
    hash.add(actuator->resolution().six());
    hash.add(actuator->repeatability().six());
  }
  for (const auto& [key, relationship] : task.relationships()) {
    hash.add("relationship");
    hash.add(key.first);
    hash.add(key.second);
    const Eigen::Matrix4d M = relationship.X_frame_sensor.matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) hash.add(M(r, c));
    }
  }
  return hash.value();
}

std::uint64_t fingerprint(const StateTable& states) {
  std::vector<const State*> sorted;
  for (const State& state : states) sorted.push_back(&state);
  std::sort(sorted.begin(), sorted.end(),
            [](const State* a, const State* b) { return fold_case(a->name()) < fold_case(b->name()); });
  Fnv1a hash;
  hash.add("state set");
  for (const State* state : sorted) {
    hash.add(fold_case(state->name()));
    hash.add(state->departure().vector());
    hash.add(state->system_noise());
    hash.add(state->tolerance());
  }
  return hash.value();
}

namespace {

std::string optional_number(const std::optional<double>& value) {
  return value ? fmt::format("{}", *value) : std::string("estimated");
}

void format_channels(const LearnedModel::PairEntry::Channels& channels, std::string& text) {
  text += fmt::format("channels {} {}\n", channels.settings.estimate_noise ? "adaptive" : "oracle",
                      channels.settings.learn_level ? "level" : "fixed");
  for (const ChannelSnapshot& c : channels.channels) {
    const ChannelState& s = c.state;
    text += fmt::format(
        "channel {} cycles {} noise {} {} covariance {} {} {} {} level-prior {} drift-prior {} drift {} "
        "origin {}\n",
        c.channel, s.cycles, s.noise.part_scatter, s.noise.reading, s.covariance(0, 0), s.covariance(0, 1),
        s.covariance(1, 0), s.covariance(1, 1), optional_number(s.level_prior),
        optional_number(s.drift_prior), s.drift, s.origin);
    // A fused servo's channel whose own level is not the estimate's (fusion.hpp): `belief`, else
    // nothing (files of unfused channels stay as they were).
    if (s.belief != 0.0) {
      text.pop_back();
      text += fmt::format(" belief {}\n", s.belief);
    }
    const NoiseLikelihood::Snapshot& l = c.likelihood;
    text += fmt::format(
        "likelihood {} prior {} {} prior-cycles {} window {} estimate {} {} level {} drift {} change {} "
        "earlier {} origin {} {} ungrouped {} since-rebuild {}\n",
        c.channel, l.prior.part_scatter, l.prior.reading, l.prior_cycles, l.window, l.estimate.part_scatter,
        l.estimate.reading, l.level, l.drift, l.change, l.earlier, l.t_origin, l.y_origin, l.ungrouped,
        l.since_rebuild);
    for (const auto& g : l.groups) {
      text +=
          fmt::format("group {} slot {} side {} readings {} moments {} {} {} {} {} {} {}\n", c.channel,
                      g.slot, g.side, g.readings, g.m.n, g.m.t, g.m.tt, g.m.y, g.m.ty, g.m.yy, g.m.within);
    }
    for (const CycleSummary& h : l.cycles) {
      text += fmt::format("held {} {} {} {} {} {}\n", c.channel, h.cycle, h.readings, h.location, h.within,
                          h.reading_noise.value_or(-1.0));  // the file's −1: not known
    }
  }
}

}  // namespace

std::string format_learned_model(const LearnedModel& model) {
  std::string text = fmt::format("SLP learned model, format {}\n", learned_model_format);
  text += "# Written by slp after every program cycle (docs/model.md, \"The servo engine\").\n";
  text += "# Vectors are x y z o a t; noises and covariances in mm² and deg², the rest in mm and degrees.\n";
  text += fmt::format("task {:016x}\n", model.task_fingerprint);
  text += fmt::format("states {:016x}\n", model.states_fingerprint);
  text += fmt::format("program-cycles {}\n", model.program_cycles);
  for (const auto& state : model.states) {
    text += fmt::format("state {} estimate {} noise {} feedback-cycles {} trend {}\n", state.name,
                        numbers(state.estimate.vector()), numbers(state.noise), state.feedback.cycles,
                        numbers(state.feedback.trend));
  }
  for (const auto& pair : model.pairs) {
    const KalmanPairState& f = pair.filter;
    text +=
        fmt::format("pair {} {} {} cycles {} P {} u {} v {} r {} Y {} Y' {}\n",
                    pair.state.empty() ? std::string("-") : pair.state, pair.actuator, pair.sensor,
                    pair.cycles, numbers(f.covariance), numbers(f.system_noise), numbers(f.measurement_noise),
                    numbers(f.mean_system_error), f.sample_weight, f.mean_weight);
    if (pair.channels) format_channels(*pair.channels, text);
  }
  for (const auto& sensor : model.sensors) {
    text += fmt::format("sensor {} noise {}\n", sensor.name, numbers(sensor.noise));
  }
  for (const auto& actuator : model.actuators) {
    text += fmt::format("actuator {} noise {}\n", actuator.name, numbers(actuator.noise));
  }
  text += "end\n";
  return text;
}

namespace {

std::optional<double> optional_number(LineParser& p, std::string_view key, std::string_view what) {
  p.keyword(key);
  // Peek: `estimated`, or a variance.
  LineParser copy = p;
  if (copy.word(what) == "estimated") {
    p = copy;
    return std::nullopt;
  }
  return p.number(what, false);
}

// `channels adaptive|oracle level|fixed`: the pair's filter settings.
void parse_channels_line(LineParser& p, LearnedModel::PairEntry& pair) {
  if (pair.channels) p.fail("a second `channels` line for one pair");
  LearnedModel::PairEntry::Channels channels;
  const std::string_view weighting = p.word("`adaptive` or `oracle`");
  if (weighting != "adaptive" && weighting != "oracle") {
    p.fail(fmt::format("expected `adaptive` or `oracle`, found `{}`", shown(weighting)));
  }
  const std::string_view level = p.word("`level` or `fixed`");
  if (level != "level" && level != "fixed") {
    p.fail(fmt::format("expected `level` or `fixed`, found `{}`", shown(level)));
  }
  channels.settings.estimate_noise = weighting == "adaptive";
  channels.settings.learn_level = level == "level";
  pair.channels = std::move(channels);
}

// `channel N cycles … belief …`: a channel's state, numbered once a pair.
void parse_channel_state(LineParser& p, int number, std::vector<ChannelSnapshot>& channels) {
  for (const ChannelSnapshot& c : channels) {
    if (c.channel == number) p.fail(fmt::format("channel {} twice for one pair", number));
  }
  ChannelSnapshot c;
  c.channel = number;
  ChannelState& s = c.state;
  s.started = true;
  s.cycles = p.integer_after("cycles", "the channel's cycles");
  p.keyword("noise");
  s.noise.part_scatter = p.number("the part scatter", false);
  s.noise.reading = p.number("the reading noise", false);
  p.keyword("covariance");
  s.covariance(0, 0) = p.number("the level's variance", false);
  s.covariance(0, 1) = p.number("a covariance");
  s.covariance(1, 0) = p.number("a covariance");
  s.covariance(1, 1) = p.number("the drift's variance", false);
  s.level_prior = optional_number(p, "level-prior", "the level's prior variance");
  s.drift_prior = optional_number(p, "drift-prior", "the drift's prior variance");
  s.drift = p.number_after("drift", "the drift");
  s.origin = p.number_after("origin", "the origin");
  if (!p.done()) s.belief = p.number_after("belief", "the channel's belief");
  channels.push_back(std::move(c));
}

// `likelihood N prior … since-rebuild …`: the channel's noise likelihood apart from its groups and
// held cycles.
void parse_likelihood_line(LineParser& p, NoiseLikelihood::Snapshot& l) {
  p.keyword("prior");
  l.prior.part_scatter = p.number("the prior part scatter", false);
  l.prior.reading = p.number("the prior reading noise", false);
  l.prior_cycles = p.number_after("prior-cycles", "the prior's cycles", false);
  p.keyword("window");
  l.window = p.count<int>("the window", NoiseLikelihood::max_window);
  if (l.window < 1) p.fail("the window is 0 cycles; it must hold at least one");
  p.keyword("estimate");
  l.estimate.part_scatter = p.number("the estimated part scatter", false);
  l.estimate.reading = p.number("the estimated reading noise", false);
  l.level = p.number_after("level", "the level");
  l.drift = p.number_after("drift", "the drift");
  l.change = p.number_after("change", "the change's cycle", false);
  l.earlier = p.number_after("earlier", "the earlier reading noise", false);
  p.keyword("origin");
  l.t_origin = p.number("the origin's cycle");
  l.y_origin = p.number("the origin's location");
  l.ungrouped = p.integer_after("ungrouped", "the ungrouped cycles");
  l.since_rebuild = p.integer_after("since-rebuild", "the cycles since the rebuild");
}

// `group N slot … moments …`: one group's moments.
void parse_group_line(LineParser& p, NoiseLikelihood::Snapshot& l) {
  NoiseLikelihood::Snapshot::GroupMoments g;
  p.keyword("slot");
  g.slot = p.count<int>("the slot", NoiseLikelihood::group_slots - 1);
  p.keyword("side");
  g.side = p.count<int>("the side", 1);
  p.keyword("readings");
  g.readings = p.integer("the readings");
  p.keyword("moments");
  g.m.n = p.number("the group's cycles", false);
  g.m.t = p.number("a moment");
  g.m.tt = p.number("a moment", false);
  g.m.y = p.number("a moment");
  g.m.ty = p.number("a moment");
  g.m.yy = p.number("a moment", false);
  g.m.within = p.number("a moment", false);
  l.groups.push_back(g);
}

// `held N …`: one cycle the window holds, oldest first.
void parse_held_line(LineParser& p, NoiseLikelihood::Snapshot& l) {
  if (static_cast<int>(l.cycles.size()) >= l.window) p.fail("more held cycles than the window");
  CycleSummary c;
  c.cycle = p.number("the cycle", false);
  c.readings = p.integer("the readings");
  c.location = p.number("the location");
  c.within = p.number("the squares within", false);
  // A negative reading noise is the file's "not known" (the estimates' cycles).
  if (const double known = p.number("the cycle's reading noise"); known >= 0.0) c.reading_noise = known;
  l.cycles.push_back(c);
}

// The state filter's lines after a pair line (docs/model.md, "The learned-model file"): `channels`,
// then for each channel its `channel` and `likelihood` lines, its `group` lines and its `held`
// cycles, oldest first. Each names its channel, which must be the last `channel` line's.
void parse_channel_line(std::string_view keyword, LineParser& p, LearnedModel& model) {
  if (model.pairs.empty()) p.fail(fmt::format("a `{}` line before any `pair` line", keyword));
  LearnedModel::PairEntry& pair = model.pairs.back();
  if (keyword == "channels") {
    parse_channels_line(p, pair);
    return;
  }
  if (!pair.channels) p.fail(fmt::format("a `{}` line before the pair's `channels` line", keyword));
  auto& channels = pair.channels->channels;
  const int number = p.count<int>("the channel", 1 << 20);
  if (keyword == "channel") {
    parse_channel_state(p, number, channels);
    return;
  }
  if (channels.empty() || channels.back().channel != number) {
    p.fail(
        fmt::format("a `{}` line for channel {}, which is not the last `channel` line's", keyword, number));
  }
  NoiseLikelihood::Snapshot& l = channels.back().likelihood;
  if (keyword == "likelihood") {
    parse_likelihood_line(p, l);
  } else if (keyword == "group") {
    parse_group_line(p, l);
  } else {  // held
    parse_held_line(p, l);
  }
}

// The first line, `SLP learned model, format N`: the format this file is written in, one this slp
// reads (the current one, 3 or the previous one).
int parse_format_line(std::string_view line, std::string_view source) {
  const std::string expected = fmt::format("SLP learned model, format {}", learned_model_format);
  std::string_view trimmed = line;
  while (!trimmed.empty() && (trimmed.back() == '\r' || trimmed.back() == ' ')) trimmed.remove_suffix(1);
  if (trimmed == "SLP learned model, format 3") return 3;
  if (trimmed == fmt::format("SLP learned model, format {}", learned_model_previous_format))
    return learned_model_previous_format;
  if (trimmed != expected) {
    if (trimmed.starts_with("SLP learned model, format ")) {
      throw LearnedModelError(
          fmt::format("{}:1: learned model: format `{}` is not format {}, 3 or {}, which this slp reads",
                      source, trimmed.substr(26), learned_model_format, learned_model_previous_format));
    }
    throw LearnedModelError(
        fmt::format("{}:1: not a learned-model file (the first line must be `{}`)", source, expected));
  }
  return learned_model_format;
}

// `state NAME estimate … trend …`.
void parse_state_line(LineParser& p, LearnedModel& model) {
  LearnedModel::StateEntry state;
  state.name = std::string(p.word("a state name"));
  state.estimate = Pose(p.six_after("estimate", "the estimate"));
  state.noise = p.six_after("noise", "the state's noise", false);
  state.feedback.cycles = p.integer_after("feedback-cycles", "the feedback cycles");
  state.feedback.trend = p.six_after("trend", "the feedback trend");
  model.states.push_back(std::move(state));
}

// `pair STATE|- ACTUATOR SENSOR cycles … Y' …` (and the previous format's `history`).
void parse_pair_line(LineParser& p, int format, LearnedModel& model) {
  LearnedModel::PairEntry pair;
  const std::string_view state = p.word("a state name or `-`");
  if (state != "-") pair.state = std::string(state);
  pair.actuator = std::string(p.word("an actuator name"));
  pair.sensor = std::string(p.word("a sensor name"));
  pair.cycles = p.integer_after("cycles", "the pair's cycles");
  pair.filter.covariance = p.six_after("P", "P", false);
  pair.filter.system_noise = p.six_after("u", "u", false);
  pair.filter.measurement_noise = p.six_after("v", "v", false);
  pair.filter.mean_system_error = p.six_after("r", "r");
  pair.filter.sample_weight = p.number_after("Y", "Y", false);
  pair.filter.mean_weight = p.number_after("Y'", "Y'", false);
  if (format == learned_model_previous_format) {
    p.keyword("history");
    for (int i = 0; i < format_2_history_vectors; ++i) p.six("the history's numbers", false);
  }
  model.pairs.push_back(std::move(pair));
}

}  // namespace

LearnedModel parse_learned_model(std::string_view text, std::string_view source) {
  LearnedModel model;
  bool have_header = false, have_task = false, have_states = false, have_end = false;
  int format = learned_model_format;
  int line_number = 0;
  std::size_t position = 0;
  while (position < text.size()) {
    std::size_t newline = text.find('\n', position);
    if (newline == std::string_view::npos) newline = text.size();
    const std::string_view line = text.substr(position, newline - position);
    position = newline + 1;
    ++line_number;

    if (!have_header) {
      format = parse_format_line(line, source);
      have_header = true;
      continue;
    }
    if (!line.empty() && line.front() == '#') continue;
    LineParser p(source, line_number, line);
    if (p.empty()) continue;
    if (have_end) p.fail("text after `end`");
    const std::string_view keyword = p.word("a keyword");
    if (keyword == "task") {
      model.task_fingerprint = p.hex("the installed task's fingerprint");
      have_task = true;
    } else if (keyword == "states") {
      model.states_fingerprint = p.hex("the state set's fingerprint");
      have_states = true;
    } else if (keyword == "program-cycles") {
      model.program_cycles =
          p.count<std::int64_t>("the number of program cycles", learned_model_max_program_cycles);
    } else if (keyword == "state") {
      parse_state_line(p, model);
    } else if (keyword == "pair") {
      parse_pair_line(p, format, model);
    } else if (format >= 4 && (keyword == "channels" || keyword == "channel" || keyword == "likelihood" ||
                               keyword == "group" || keyword == "held")) {
      parse_channel_line(keyword, p, model);
    } else if (keyword == "sensor" || keyword == "actuator") {
      LearnedModel::NoiseEntry entry;
      entry.name = std::string(p.word("a name"));
      entry.noise = p.six_after("noise", "the noise", false);
      (keyword == "sensor" ? model.sensors : model.actuators).push_back(std::move(entry));
    } else if (keyword == "end") {
      have_end = true;
    } else {
      p.fail(
          fmt::format("unknown line `{}` (expected task, states, program-cycles, state, pair, channels, "
                      "channel, likelihood, group, held, sensor, actuator or end)",
                      keyword));
    }
    p.end();
  }
  if (!have_header) throw LearnedModelError(fmt::format("{}: learned model: the file is empty", source));
  if (!have_task || !have_states) {
    throw LearnedModelError(
        fmt::format("{}: learned model: the `task` and `states` fingerprints are missing", source));
  }
  if (!have_end) {
    throw LearnedModelError(fmt::format("{}: learned model: the file is incomplete (no `end` line)", source));
  }
  return model;
}

namespace {

// `TARGET.tmp-PID` is the temporary a writer renames over TARGET (write_file_atomically), and a
// killed one leaves behind. The PID of `name` if it is exactly `model_name.tmp-DIGITS`.
std::optional<long> temporary_pid(std::string_view name, std::string_view model_name) {
  const std::string prefix = fmt::format("{}.tmp-", model_name);
  if (name.size() <= prefix.size() || name.substr(0, prefix.size()) != prefix) return std::nullopt;
  const std::string_view digits = name.substr(prefix.size());
  if (digits.size() > 9 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  long pid = 0;
  std::from_chars(digits.data(), digits.data() + digits.size(), pid);
  return pid > 0 ? std::optional<long>(pid) : std::nullopt;
}

// What writing `target` needs, checked without changing anything: the folder exists, and the
// target is a regular file or none yet.
void check_model_target(const std::filesystem::path& target) {
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) {
      throw LearnedModelError(fmt::format(
          "`{}` is {}, not a regular file (a learned model is written by renaming a new file over it)",
          target.string(), describe_file_type(std::filesystem::status(target))));
    }
    return;
  }
  if (errno != ENOENT) {
    throw LearnedModelError(fmt::format("cannot look at `{}`: {}", target.string(), system_error_text()));
  }
  const std::filesystem::path folder = target.parent_path();
  if (::stat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    throw LearnedModelError(fmt::format("the folder `{}` does not exist", folder.string()));
  }
}

}  // namespace

void write_learned_model_file(const std::filesystem::path& path, const LearnedModel& model) {
  const std::string text = format_learned_model(model);
  try {
    check_model_target(resolve_symlinks(path));
    write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {  // LearnedModelError, AtomicWriteError
    throw LearnedModelError(fmt::format("cannot write the learned model `{}`: {}", path.string(), e.what()));
  }
}

LearnedModelLock::LearnedModelLock(const std::filesystem::path& path) : target_(resolve_symlinks(path)) {
  check_model_target(target_);
  const std::filesystem::path folder = target_.parent_path();
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw LearnedModelError(
        fmt::format("cannot write new files in the folder `{}`: {}", folder.string(), system_error_text()));
  }
  lock_ = target_;
  lock_ += ".lock";
  // A run that writes no model removes the lock as it ends (the destructor), so the lock taken
  // must still be the file of that name: one unlinked between this open and the flock is no lock,
  // and is opened again.
  for (int attempt = 0;; ++attempt) {
    fd_ = ::open(lock_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY, 0666);
    if (fd_ < 0 && errno == EACCES) fd_ = ::open(lock_.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY);
    if (fd_ < 0) {
      throw LearnedModelError(
          fmt::format("cannot open the lock `{}`: {}", lock_.string(), system_error_text()));
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw LearnedModelError(fmt::format("the lock `{}` is not a regular file", lock_.string()));
    }
    while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      if (errno == EINTR) continue;
      const bool held = errno == EWOULDBLOCK;
      const std::string reason = system_error_text();
      ::close(fd_);
      if (held) {
        throw LearnedModelError(fmt::format(
            "another run is writing this learned model (it holds the lock `{}`); wait for it to end, or "
            "write another model",
            lock_.string()));
      }
      throw LearnedModelError(fmt::format("cannot lock `{}`: {}", lock_.string(), reason));
    }
    struct stat named {};
    if (::lstat(lock_.c_str(), &named) == 0 && named.st_dev == st.st_dev && named.st_ino == st.st_ino) break;
    ::close(fd_);
    if (attempt == 100) {
      throw LearnedModelError(
          fmt::format("the lock `{}` keeps being removed by another run; try again", lock_.string()));
    }
  }
  // Under the lock no other writer is between creating a temporary and renaming it: one whose
  // process is gone, or that is older than any write takes (its PID reused since), is left over.
  const auto now = std::filesystem::file_time_type::clock::now();
  const std::string model_name = target_.filename().string();
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::optional<long> pid = temporary_pid(entry.path().filename().string(), model_name);
    if (!pid || *pid == static_cast<long>(::getpid())) continue;
    std::error_code entry_ec;
    if (!entry.is_regular_file(entry_ec) || entry.is_symlink(entry_ec)) continue;
    const bool gone = ::kill(static_cast<pid_t>(*pid), 0) != 0 && errno == ESRCH;
    const auto modified = entry.last_write_time(entry_ec);
    const bool old = !entry_ec && now - modified > std::chrono::minutes(10);
    if ((gone || old) && ::unlink(entry.path().c_str()) == 0) ++removed_;
  }
}

LearnedModelLock::~LearnedModelLock() {
  if (fd_ < 0) return;
  // No model, no lock: a run refused before its first cycle (or that ended before writing one)
  // leaves nothing beside the model's name. Under the lock, so that no other run is between its
  // open and its check that it locked the named file.
  struct stat model {};
  if (::lstat(target_.c_str(), &model) != 0 && errno == ENOENT) ::unlink(lock_.c_str());
  ::close(fd_);  // and with it the lock
}

LearnedModel read_learned_model_file(const std::filesystem::path& path) {
  // A regular file of bounded size only: a device or a pipe is refused, not read or waited for.
  const FileText file = read_input_file(path);
  if (!file.text) {
    throw LearnedModelError(fmt::format("cannot read the learned model `{}`: {}", path.string(), file.error));
  }
  return parse_learned_model(*file.text, path.string());
}

void check_learned_model_fits(const LearnedModel& model, std::uint64_t task_fingerprint,
                              std::uint64_t states_fingerprint, std::string_view source) {
  if (model.task_fingerprint != task_fingerprint) {
    throw LearnedModelError(fmt::format(
        "{}: the learned model was learned with another installed task (fingerprint {:016x}, this task's is "
        "{:016x}); use the task it was learned with, or start without --resume",
        source, model.task_fingerprint, task_fingerprint));
  }
  if (model.states_fingerprint != states_fingerprint) {
    throw LearnedModelError(fmt::format(
        "{}: the learned model was learned with another state set (fingerprint {:016x}, these states' is "
        "{:016x}); use the state file it was learned with, or start without --resume",
        source, model.states_fingerprint, states_fingerprint));
  }
}

}  // namespace slp
