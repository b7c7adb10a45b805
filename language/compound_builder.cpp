#include "language/compound_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

#include "grammar/parse.hpp"
#include "language/cell_builder.hpp"
#include "language/scope_exit.hpp"
#include "names/names.hpp"
#include "runtime/compound_sensor.hpp"
#include "runtime/definition_error.hpp"

namespace slp {
namespace {

// A term as written: `factor · attribute OF object`, its ranges where they stand in the file.
struct WrittenTerm {
  const Name* attribute = nullptr;
  const Name* object = nullptr;
  double factor = 1.0;
  SourceRange range;
  SourceRange attribute_range;
  SourceRange object_range;
};

// An expression reduced to a sum of terms and a constant; none when it is not such a sum (reported).
struct WrittenSum {
  std::vector<WrittenTerm> terms;
  double constant = 0.0;
};

constexpr std::string_view what_it_is =
    "a compound attribute is a sum of attributes of sensors with constant factors";

class Reducer {
 public:
  Reducer(SourcePosition at, std::vector<Diagnostic>& diagnostics) : at_(at), diagnostics_(diagnostics) {}

  std::optional<WrittenSum> reduce(const Expression& e) {
    return std::visit([&](const auto& node) { return reduce(node, e.range); }, e.node);
  }

 private:
  std::optional<WrittenSum> fail(const SourceRange& range, std::string why) {
    diagnostics_.push_back(placed(make_error(range, fmt::format("{}: {}", what_it_is, why))));
    return std::nullopt;
  }

  static WrittenSum scaled(WrittenSum sum, double factor) {
    for (WrittenTerm& t : sum.terms) t.factor *= factor;
    sum.constant *= factor;
    return sum;
  }

  std::optional<WrittenSum> reduce(const NumberLiteral& n, const SourceRange&) {
    return WrittenSum{{}, n.value};
  }
  std::optional<WrittenSum> reduce(const VariableExpression& v, const SourceRange& range) {
    return fail(range, fmt::format("`{}` is no reading (write `ATTRIBUTE OF SENSOR`)", v.name.spelling));
  }
  std::optional<WrittenSum> reduce(const OfExpression& of, const SourceRange& range) {
    return WrittenSum{{WrittenTerm{&*of.attribute, &*of.object, 1.0, placed(range),
                                   placed(of.attribute->range), placed(of.object->range)}},
                      0.0};
  }
  std::optional<WrittenSum> reduce(const CallExpression& call, const SourceRange& range) {
    return fail(range, fmt::format("`{}` is not", call.name->spelling));
  }
  std::optional<WrittenSum> reduce(const VectorExpression&, const SourceRange& range) {
    return fail(range, "a vector is not");
  }
  std::optional<WrittenSum> reduce(const UnaryExpression& u, const SourceRange& range) {
    if (u.op == UnaryOperator::logical_not) return fail(range, "`NOT` is not");
    auto operand = reduce(*u.operand);
    if (!operand) return std::nullopt;
    return u.op == UnaryOperator::negate ? scaled(std::move(*operand), -1.0) : std::move(*operand);
  }
  std::optional<WrittenSum> reduce(const BinaryExpression& b, const SourceRange&) {
    const bool arithmetic = b.op == BinaryOperator::add || b.op == BinaryOperator::subtract ||
                            b.op == BinaryOperator::multiply || b.op == BinaryOperator::divide;
    if (!arithmetic) return fail(b.operator_range, "a comparison or a logical operator is not");
    auto left = reduce(*b.left);
    auto right = reduce(*b.right);
    if (!left || !right) return std::nullopt;
    switch (b.op) {
      case BinaryOperator::add:
      case BinaryOperator::subtract: {
        WrittenSum sum = std::move(*left);
        WrittenSum other = scaled(std::move(*right), b.op == BinaryOperator::add ? 1.0 : -1.0);
        for (WrittenTerm& t : other.terms) sum.terms.push_back(t);
        sum.constant += other.constant;
        return sum;
      }
      case BinaryOperator::multiply:
        if (left->terms.empty()) return scaled(std::move(*right), left->constant);
        if (right->terms.empty()) return scaled(std::move(*left), right->constant);
        return fail(b.operator_range, "this `*` multiplies two readings");
      default:  // divide
        if (!right->terms.empty()) return fail(b.operator_range, "this `/` divides by a reading");
        if (right->constant == 0.0) return fail(b.operator_range, "this `/` divides by zero");
        return scaled(std::move(*left), 1.0 / right->constant);
    }
  }

  Diagnostic placed(Diagnostic d) const { return placed_in_line(std::move(d), at_); }
  SourceRange placed(const SourceRange& range) const {
    return placed_in_line(make_error(range, {}), at_).range;
  }

  SourcePosition at_;
  std::vector<Diagnostic>& diagnostics_;
};

// One compound attribute on its way: what it says, and what it comes to in simple sensors.
struct Pending {
  std::size_t compound = 0;  // in the records
  std::size_t attribute = 0;
  std::optional<WrittenSum> written;  // none: its expression was reported
  enum class Stage { waiting, expanding, done, failed } stage = Stage::waiting;
  CompoundFormula formula;
};

class Expander {
 public:
  Expander(const std::vector<CompoundRecord>& records, const InstalledTask& task,
           std::vector<Pending>& pending, std::vector<Diagnostic>& diagnostics)
      : records_(records), task_(task), pending_(pending), diagnostics_(diagnostics) {}

  // Expands every attribute; false for one that failed (its error reported once, where it lies).
  bool expand(std::size_t index) {
    Pending& p = pending_[index];
    if (p.stage == Pending::Stage::done) return true;
    if (p.stage == Pending::Stage::failed || !p.written) return false;
    p.stage = Pending::Stage::expanding;
    stack_.push_back(index);
    bool ok = true;
    CompoundFormula formula;
    formula.constant = p.written->constant;
    for (const WrittenTerm& term : p.written->terms) ok = add_term(term, formula) && ok;
    stack_.pop_back();
    p.stage = ok ? Pending::Stage::done : Pending::Stage::failed;
    if (ok) p.formula = std::move(formula);
    return ok;
  }

 private:
  std::string spelled(std::size_t index) const {
    const Pending& p = pending_[index];
    const CompoundRecord& r = records_[p.compound];
    return fmt::format("`{} OF {}`", r.attributes[p.attribute].name.spelling, r.name.spelling);
  }

  static void merge(CompoundFormula& into, const CompoundTerm& term) {
    for (CompoundTerm& t : into.terms) {
      if (t.part == term.part && t.attribute == term.attribute) {
        t.factor += term.factor;
        return;
      }
    }
    into.terms.push_back(term);
  }

  std::optional<std::size_t> pending_of(const Name& object, const Name& attribute) const {
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      const CompoundRecord& r = records_[pending_[i].compound];
      if (r.name.key == object.key && r.attributes[pending_[i].attribute].name.key == attribute.key) return i;
    }
    return std::nullopt;
  }

  const CompoundRecord* compound_named(const Name& object) const {
    for (const CompoundRecord& r : records_) {
      if (r.name.key == object.key) return &r;
    }
    return nullptr;
  }

  bool add_term(const WrittenTerm& term, CompoundFormula& formula) {
    const Name& object = *term.object;
    const Name& attribute = *term.attribute;
    if (const Sensor* sensor = task_.find_sensor(object.key); sensor && !sensor->is_compound()) {
      const auto index = sensor->attribute_index(attribute.key);
      if (!index) {
        std::string names;
        for (const Attribute& a : sensor->attributes()) names += (names.empty() ? "" : ", ") + a.name;
        diagnostics_.push_back(make_error(
            term.attribute_range, fmt::format("sensor `{}` has no attribute `{}` (its attributes: {})",
                                              sensor->name(), attribute.spelling, names)));
        return false;
      }
      merge(formula, CompoundTerm{sensor->slot(), *index, term.factor});
      return true;
    }
    if (const CompoundRecord* compound = compound_named(object)) {
      const auto index = pending_of(object, attribute);
      if (!index) {
        std::string names;
        for (const CompoundAttributeRecord& a : compound->attributes)
          names += (names.empty() ? "" : ", ") + a.name.spelling;
        diagnostics_.push_back(
            make_error(term.attribute_range,
                       fmt::format("compound sensor `{}` has no attribute `{}` (its attributes: {})",
                                   compound->name.spelling, attribute.spelling, names)));
        return false;
      }
      if (pending_[*index].stage == Pending::Stage::expanding) {
        std::string chain;
        bool in_loop = false;
        for (const std::size_t s : stack_) {
          in_loop = in_loop || s == *index;
          if (in_loop) chain += spelled(s) + " reads ";
        }
        chain += spelled(*index);
        diagnostics_.push_back(
            make_error(term.range, stack_.back() == *index
                                       ? fmt::format("compound attribute {} reads itself", spelled(*index))
                                       : fmt::format("a loop of compound sensors: {}", chain)));
        return false;
      }
      if (!expand(*index)) return false;
      for (const CompoundTerm& t : pending_[*index].formula.terms)
        merge(formula, CompoundTerm{t.part, t.attribute, t.factor * term.factor});
      formula.constant += term.factor * pending_[*index].formula.constant;
      return true;
    }
    if (task_.find_actuator(object.key)) {
      diagnostics_.push_back(make_error(
          term.range, fmt::format("`{} OF {}` is where an actuator is; a compound sensor reads sensors",
                                  attribute.spelling, object.spelling)));
      return false;
    }
    std::string names;
    for (const Sensor& s : task_.sensors()) names += (names.empty() ? "" : ", ") + s.name();
    for (const CompoundRecord& r : records_) names += (names.empty() ? "" : ", ") + r.name.spelling;
    diagnostics_.push_back(
        make_error(term.object_range,
                   fmt::format("no sensor `{}` is described (the sensors: {})", object.spelling, names)));
    return false;
  }

  const std::vector<CompoundRecord>& records_;
  const InstalledTask& task_;
  std::vector<Pending>& pending_;
  std::vector<Diagnostic>& diagnostics_;
  std::vector<std::size_t> stack_;
};

std::optional<WrittenSum> read_expression(const CompoundAttributeRecord& r, std::vector<Expression>& kept,
                                          std::vector<Diagnostic>& diagnostics) {
  const SourcePosition at = r.expression_range.begin;
  const SourceFile text(std::string(r.expression_range.file_name()), r.expression_text);
  ExpressionResult parsed = parse_expression(text);
  if (!parsed.expression) {
    for (Diagnostic& d : parsed.diagnostics) diagnostics.push_back(placed_in_line(std::move(d), at));
    return std::nullopt;
  }
  kept.push_back(std::move(*parsed.expression));
  return Reducer(at, diagnostics).reduce(kept.back());
}

}  // namespace

void build_compounds(const std::vector<CompoundRecord>& records, InstalledTask& task,
                     std::vector<Diagnostic>& all_diagnostics) {
  // Found expression by expression and then term by term; reported in the order of the file.
  std::vector<Diagnostic> diagnostics;
  const ScopeExit report([&] {
    std::stable_sort(diagnostics.begin(), diagnostics.end(), [](const Diagnostic& a, const Diagnostic& b) {
      const SourcePosition& p = a.range.begin;
      const SourcePosition& q = b.range.begin;
      return p.line != q.line ? p.line < q.line : p.column < q.column;
    });
    for (Diagnostic& d : diagnostics) all_diagnostics.push_back(std::move(d));
  });
  // Every expression is read first (the terms point into the kept trees), then expanded, so that a
  // compound may read one described after it.
  std::vector<std::vector<Expression>> kept(records.size());
  std::vector<Pending> pending;
  for (std::size_t c = 0; c < records.size(); ++c) {
    kept[c].reserve(records[c].attributes.size());
    for (std::size_t a = 0; a < records[c].attributes.size(); ++a) {
      Pending p;
      p.compound = c;
      p.attribute = a;
      p.written = read_expression(records[c].attributes[a], kept[c], diagnostics);
      pending.push_back(std::move(p));
    }
  }
  Expander expander(records, task, pending, diagnostics);
  for (std::size_t i = 0; i < pending.size(); ++i) expander.expand(i);

  std::size_t first = 0;
  for (const CompoundRecord& r : records) {
    const std::size_t count = r.attributes.size();
    bool ok = true;
    std::vector<CompoundFormula> formulas;
    std::vector<std::string> names;
    std::vector<AttributeCorrection> corrections;
    for (std::size_t a = 0; a < count; ++a) {
      const Pending& p = pending[first + a];
      ok = ok && p.stage == Pending::Stage::done;
      formulas.push_back(p.formula);
      const CompoundAttributeRecord& attribute = r.attributes[a];
      names.push_back(attribute.name.spelling);
      corrections.push_back(
          {Eigen::Vector3d(attribute.translation.values[0], attribute.translation.values[1],
                           attribute.translation.values[2]),
           Eigen::Vector3d(attribute.rotation_axis.values[0], attribute.rotation_axis.values[1],
                           attribute.rotation_axis.values[2])});
    }
    first += count;
    if (!ok) continue;
    try {
      for (std::size_t a = 0; a < count; ++a) {
        std::vector<CompoundTerm>& terms = formulas[a].terms;  // a part that cancels is no part
        terms.erase(
            std::remove_if(terms.begin(), terms.end(), [](const CompoundTerm& t) { return t.factor == 0.0; }),
            terms.end());
        if (terms.empty()) {
          throw DefinitionError(DefinitionKind::attribute, names[a],
                                fmt::format("compound attribute `{} OF {}` reads no sensor: its parts cancel "
                                            "and it is a constant",
                                            names[a], r.name.spelling),
                                r.name.spelling);
        }
      }
      const Sensor& frame = task.sensors().at(formulas.front().terms.front().part);
      Sensor compound =
          Sensor::compound(r.name.spelling, frame.mounting(), names, corrections, formulas, Vector6::Zero());
      apply_extension_lines(compound, r.size_functions, r.ranges, r.met_bands, {}, diagnostics);
      apply_masks(compound, r.masks, diagnostics);
      compound.set_noise(compound_noise(compound, task.sensors(),
                                        [&](std::size_t part) { return task.sensors().at(part).noise(); }));
      task.add_compound(std::move(compound));
    } catch (const DefinitionError& e) {
      const auto at = std::find_if(r.attributes.begin(), r.attributes.end(),
                                   [&](const auto& a) { return same_name(a.name.spelling, e.name()); });
      diagnostics.push_back(make_error(at != r.attributes.end() ? at->range : r.name.range, e.what()));
    } catch (const std::exception& e) {  // a size function that fails at ±1 (its slope is asked there)
      diagnostics.push_back(make_error(r.name.range, e.what()));
    }
  }
}

}  // namespace slp
