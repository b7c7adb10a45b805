// `slp define actuator` (docs/commands.md): the dialogue that writes an actuator file.
#include "interpreter/define_command.hpp"
#include "interpreter/define_drafts.hpp"

namespace slp {

namespace fs = std::filesystem;
using namespace drafts;

namespace {

struct ActuatorDraft {
  std::string name = "actuator";
  std::string address = "0";
  std::string resolution_translational = "0";
  std::string resolution_rotational = "0";
  std::string repeatability_translational = "0";
  std::string repeatability_rotational = "0";

  std::string file() const {
    return fmt::format("{}, {}\n{}, {}\n{}, {}\n", name, address, resolution_translational,
                       resolution_rotational, repeatability_translational, repeatability_rotational);
  }
  // As an installed task would hold it: the cell's checks (the limits, no negative resolution, no
  // actuator called `world`) are the task's.
  std::string installed() const { return fmt::format("0\n1\n{}", file()); }
  std::optional<std::string> error() const {
    if (auto e = actuator_file_error(file())) return e;
    return installed_task_error(installed());
  }
};

}  // namespace

std::string define_actuator(Dialogue& dialogue, const DefineOptions& options) {
  ActuatorDraft draft;
  const auto field = [&](std::string ActuatorDraft::*member, std::string_view what) {
    return [&draft, member, what](const std::string& answer) -> std::optional<std::string> {
      if (auto e = one_item(answer, what)) return e;
      ActuatorDraft trial = draft;
      trial.*member = answer;
      return trial.error();
    };
  };
  draft.name = dialogue.ask({"the actuator's name", {}, {}},
                            [&](const std::string& answer) -> std::optional<std::string> {
                              if (auto e = name_error(answer, "the name of an actuator")) return e;
                              if (auto e = field(&ActuatorDraft::name, "a single name")(answer)) return e;
                              return taken_file(options, target_of(options, answer, "act"));
                            });
  const std::string& n = draft.name;
  draft.address = dialogue.ask({fmt::format("the bus address of `{}` (0-255)", n), {}, {}},
                               field(&ActuatorDraft::address, "a single whole number"));
  draft.resolution_translational =
      dialogue.ask({fmt::format("the translational resolution of `{}` (mm)", n), {}, {}},
                   field(&ActuatorDraft::resolution_translational, "a single number"));
  draft.resolution_rotational =
      dialogue.ask({fmt::format("the rotational resolution of `{}` (degrees)", n), {}, {}},
                   field(&ActuatorDraft::resolution_rotational, "a single number"));
  draft.repeatability_translational =
      dialogue.ask({fmt::format("the translational repeatability of `{}` (mm)", n), {}, {}},
                   field(&ActuatorDraft::repeatability_translational, "a single number"));
  draft.repeatability_rotational =
      dialogue.ask({fmt::format("the rotational repeatability of `{}` (degrees)", n), {}, {}},
                   field(&ActuatorDraft::repeatability_rotational, "a single number"));
  if (auto e = draft.error()) throw DefineError(fmt::format("the actuator is not valid: {}", *e), 1);
  const fs::path path = target_of(options, draft.name, "act");
  dialogue.finish();
  write_definition(path, draft.file());
  return path.string();
}

}  // namespace slp
