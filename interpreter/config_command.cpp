#include "interpreter/config_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <ostream>

#include "language/cell_builder.hpp"
#include "language/diagnostic_output.hpp"
#include "runtime/speed.hpp"

namespace slp {

namespace {

// A value read from a file: the shortest form that reads back.
std::string given(double v) { return fmt::format("{}", v == 0.0 ? 0.0 : v); }
// A derived value (sensitivity, noise): three significant digits.
std::string derived(double v) { return fmt::format("{:.3g}", v == 0.0 ? 0.0 : v); }

template <class Format>
std::string six(const Vector6& v, Format format) {
  std::string s = "(";
  for (int i = 0; i < 6; ++i) s += (i ? ", " : "") + format(v[i]);
  return s + ")";
}

std::string three(const Eigen::Vector3d& v) {
  return fmt::format("({}, {}, {})", given(v.x()), given(v.y()), given(v.z()));
}

void print_sensors(const InstalledTask& task, std::ostream& out) {
  out << "Sensors\n";
  for (const Sensor& s : task.sensors()) {
    std::vector<std::string> names;
    for (const Attribute& a : s.attributes()) names.push_back(a.name);
    if (s.is_compound()) {
      // docs/definitions.md, "Compound sensors": no slave; its frame and blocks its first part's.
      const Sensor& frame = task.sensors().at(s.parts().front());
      out << fmt::format("  {}: compound, {}, in the frame of `{}`\n", s.name(), to_string(s.mounting()),
                         frame.name());
      out << fmt::format("    attributes     {}\n", fmt::join(names, ", "));
      out << fmt::format("    noise          {}   (derived from its parts', sensor frame)\n",
                         six(s.noise(), derived));
      for (std::size_t i = 0; i < s.attributes().size(); ++i) {
        const CompoundFormula& formula = s.formulas()[i];
        std::string sum;
        for (const CompoundTerm& t : formula.terms) {
          const Sensor& part = task.sensors().at(t.part);
          const double f = t.factor;
          const std::string term = fmt::format("{} OF {}", part.attribute(t.attribute).name, part.name());
          const std::string factor =
              std::abs(f) == 1.0 ? std::string() : fmt::format("{} * ", given(std::abs(f)));
          sum += sum.empty() ? fmt::format("{}{}{}", f < 0 ? "-" : "", factor, term)
                             : fmt::format(" {} {}{}", f < 0 ? "-" : "+", factor, term);
        }
        if (formula.constant != 0.0)
          sum += fmt::format(" {} {}", formula.constant < 0 ? "-" : "+", given(std::abs(formula.constant)));
        out << fmt::format("    {:<14} reads {}\n", s.attribute(i).name, sum);
      }
    } else {
      out << fmt::format("  {}: {}, address {}, activation {}\n", s.name(), to_string(s.mounting()),
                         s.address(), s.activation());
      out << fmt::format("    attributes     {}\n", fmt::join(names, ", "));
      out << fmt::format("    noise          {}   (variance, sensor frame)\n", six(s.noise(), given));
    }
    if (!s.size_text().empty())
      out << fmt::format("    size           {}   (every attribute without its own)\n", s.size_text());
    for (const Attribute& a : s.attributes()) {
      std::string line =
          fmt::format("    {:<14} correction {}, {}", a.name, three(a.correction.p), three(a.correction.q));
      if (a.range) line += fmt::format("; range {} to {}", given(a.range->low), given(a.range->high));
      if (a.met_band > 0) line += fmt::format("; met within {}", given(a.met_band));
      if (!a.size_text.empty()) line += fmt::format("; size {}", a.size_text);
      if (a.free_reading) line += fmt::format("; reads {} in free space", given(*a.free_reading));
      if (a.mask) {  // docs/definitions.md, `mask`
        std::string kept;
        for (std::size_t i = 0; i < 6; ++i) {
          if ((*a.mask)[static_cast<int>(i)] != 0.0)
            kept += fmt::format("{}{}", kept.empty() ? "" : " ", component_names[i]);
        }
        line += fmt::format("; corrects {} only", kept);
      }
      out << line << '\n';
    }
  }
}

void print_actuators(const InstalledTask& task, std::ostream& out) {
  out << "Actuators\n";
  for (const Actuator& a : task.actuators()) {
    out << fmt::format("  {}: address {}\n", a.name(), a.address());
    out << fmt::format("    resolution     {}\n", six(a.resolution().six(), given));
    out << fmt::format("    repeatability  {}\n", six(a.repeatability().six(), given));
    out << fmt::format("    noise          {}   (derived: repeatability²/3 + resolution²/12)\n",
                       six(a.initial_noise(), derived));
  }
}

void print_relationships(const InstalledTask& task, std::ostream& out) {
  out << "Relationships\n";
  for (const auto& [key, r] : task.relationships()) {
    if (const Sensor* s = task.find_sensor(r.sensor); s && s->is_compound()) continue;  // its first part's
    out << fmt::format("  {} {}: {}\n", r.actuator.empty() ? "world" : r.actuator, r.sensor,
                       r.actuator.empty() ? "static, sensor to world" : "dynamic, sensor to actuator");
    const Eigen::Matrix4d M = r.X_frame_sensor.matrix();
    for (int i = 0; i < 4; ++i) {
      out << fmt::format("    {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f}\n", M(i, 0) + 0.0, M(i, 1) + 0.0,
                         M(i, 2) + 0.0, M(i, 3) + 0.0);
    }
  }
  for (const Sensor& s : task.sensors()) {
    if (s.is_static() || s.is_compound()) continue;
    for (const Actuator& a : task.actuators()) {
      if (!task.can_servo(a.name(), s.name()))
        out << fmt::format("  {} {}: not applicable\n", a.name(), s.name());
    }
  }
}

// Only when the installed task has I/O lines (docs/definitions.md, *Digital I/O*).
void print_io(const InstalledTask& task, std::ostream& out) {
  if (task.io_channels().empty()) return;
  out << "Digital I/O\n";
  for (const IoChannel& c : task.io_channels().all()) {
    out << fmt::format("  {} {} of {}: address {}, bit {}\n", c.is_output() ? "output" : "input", c.name,
                       c.device, c.address, c.bit);
  }
}

void print_states(const StateTable& states, std::ostream& out) {
  out << "States\n";
  for (const State& s : states) {
    out << fmt::format("  {}\n", s.name());
    out << fmt::format("    departure      {}\n", six(s.departure().vector(), given));
    out << fmt::format("    system noise   {}\n", six(s.system_noise(), given));
    out << fmt::format("    tolerance      {}\n", six(s.tolerance(), given));
    out << fmt::format("    sensitivity    {}\n", six(sensitivity(s.tolerance()), derived));
    out << fmt::format("    position       {}\n", six(s.taught().vector(), given));
  }
}

}  // namespace

int run_config(const DefinitionPaths& paths, std::ostream& out, std::ostream& err) {
  if (!paths.task && !paths.states && !paths.positions) {
    err << "slp config: give the definitions with --task, --states and/or --positions\n";
    return 2;
  }
  SourceMap sources;
  DefinitionLoad load;
  CellDefinitions cell;
  if (const int status = load_command_line_cell(paths, sources, load, cell, err); status != 0) return status;
  for (const std::string& file : load.records.files) out << "Definitions from " << file << '\n';
  if (cell.task) {
    print_sensors(*cell.task, out);
    print_actuators(*cell.task, out);
    print_relationships(*cell.task, out);
    print_io(*cell.task, out);
  }
  if (cell.states) print_states(*cell.states, out);
  return 0;
}

}  // namespace slp
