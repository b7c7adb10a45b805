#pragma once
// When a secured participant's permissions are valid (docs/devices.md, "A secured cell"): the
// `validity` of its signed permissions document (`not_before`, `not_after`). DDS Security refuses
// a participant outside it: Cyclone will not make one whose permissions have expired, deletes one
// whose permissions expire while it runs (it goes on as a process, silent on the bus), and every
// other participant refuses it. So slp reads the dates itself, to say so in words of its own.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace slp {

struct PermissionsValidity {
  std::string file;             // the permissions document: FOLDER/permissions.p7s
  std::int64_t not_before_s{};  // seconds since 1970, UTC
  std::int64_t not_after_s{};
  std::string not_before;  // as the document writes them: "2026-12-24T12:28:31"
  std::string not_after;
};

// An xs:dateTime as a permissions document writes it, `YYYY-MM-DDTHH:MM:SS`, with fractions of a
// second (dropped) and a zone (`Z`, `+01:00`) optional, none meaning UTC: seconds since 1970, UTC.
std::optional<std::int64_t> parse_date_time(std::string_view text);

// The validity of `folder`'s permissions document, read from its signed text (S/MIME clear-signed,
// as tools/make-secure-cell writes it). With several grants, the earliest `not_before` and the
// latest `not_after` of them (slp does not read which grant the participant's certificate names,
// so it never refuses what DDS Security would take). Nothing when the file cannot be read or gives
// no validity it can read: DDS Security then judges it alone, in its own words.
std::optional<PermissionsValidity> permissions_validity(const std::string& folder);

// Empty when `validity` holds at `now_s` (seconds since 1970); else what is wrong, in words:
// "the permissions document cell/run/permissions.p7s expired at 2026-12-23T00:00:00 (its
// not_after; now 2026-12-25T12:30:00 UTC)".
std::string permissions_problem(const PermissionsValidity& validity, std::int64_t now_s);

// `seconds` since 1970 as "2026-12-25T12:30:00 UTC".
std::string utc_text(std::int64_t seconds);

// Seconds since 1970 now, on the system clock (the clock DDS Security judges validity by).
std::int64_t seconds_now();

}  // namespace slp
