#pragma once
// The report page of `slp run --report FILE.html` (docs/commands.md, *The report page*): one HTML
// file with everything inline (no script, no style sheet or font fetched), its plots drawn by
// svg_plot.hpp. Per (state, sensor) pair: the true error against the tolerance band with the state
// filter's uncertainty, the gain, the noises, the readings and moves of each servo, alarms and
// faults as marks; a timeline of the events; for `--seeds` the spread over the seeds.

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "language/run_history.hpp"
#include "language/run_options.hpp"

namespace slp {

// What the page's title and first lines say.
struct ReportTitle {
  std::string program;  // as named (`<stdin>`)
  std::uint64_t first_seed = 1, last_seed = 1;
  std::string weighting;  // "adaptive", "adaptive (published estimator)"
  std::string feedback;
  int cycles = 0;       // asked
  std::string outcome;  // "30 cycles completed", "stopped in cycle 3 of 5", ...
};

// The page of one run (one history) or of a study (one history per seed, in seed order).
std::string report_page(const ReportTitle& title, const std::vector<const RunHistory*>& runs);

// Writes `page` to `path` whole (write a new file, fsync, rename: docs/commands.md, *Files*): 0, or
// 2 after reporting `path: error: --report: cannot write: ...` on `err`.
int write_report_page(const std::string& path, const std::string& page, std::ostream& err);

// The page of one `slp run` of `program` with `options` (its --report), which completed
// `cycles_completed` cycles and ended with `status`, written to options.report_page: 0 or 2.
int write_run_page(const std::string& program, const RunOptions& options, int cycles_completed, int status,
                   const RunHistory& history, std::ostream& err);

// A title's weighting, feedback and cycles from the options.
ReportTitle report_title(const std::string& program, const RunOptions& options);

}  // namespace slp
