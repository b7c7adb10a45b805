#include "bus/permissions.hpp"

#include <fmt/format.h>

#include <cctype>
#include <chrono>
#include <fstream>

namespace slp {
namespace {

// Days since 1970-01-01 of a date of the proleptic Gregorian calendar (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

// `count` digits at `at` of `text` as a number, or -1.
int digits(std::string_view text, std::size_t at, std::size_t count) {
  if (at + count > text.size()) return -1;
  int value = 0;
  for (std::size_t i = at; i < at + count; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(text[i]))) return -1;
    value = value * 10 + (text[i] - '0');
  }
  return value;
}

std::string_view trimmed(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
  return text;
}

// The text of the first `<tag>...</tag>` within `block`, if any.
std::optional<std::string_view> element(std::string_view block, std::string_view tag) {
  const std::string open = fmt::format("<{}>", tag);
  const std::string close = fmt::format("</{}>", tag);
  const std::size_t start = block.find(open);
  if (start == std::string_view::npos) return std::nullopt;
  const std::size_t end = block.find(close, start + open.size());
  if (end == std::string_view::npos) return std::nullopt;
  return trimmed(block.substr(start + open.size(), end - start - open.size()));
}

}  // namespace

std::optional<std::int64_t> parse_date_time(std::string_view text) {
  text = trimmed(text);
  // YYYY-MM-DDTHH:MM:SS
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || text[10] != 'T' || text[13] != ':' ||
      text[16] != ':')
    return std::nullopt;
  const int year = digits(text, 0, 4), month = digits(text, 5, 2), day = digits(text, 8, 2);
  const int hour = digits(text, 11, 2), minute = digits(text, 14, 2), second = digits(text, 17, 2);
  if (year < 0 || month < 1 || month > 12 || day < 1 || day > 31 || hour < 0 || hour > 23 || minute < 0 ||
      minute > 59 || second < 0 || second > 60)
    return std::nullopt;
  std::size_t at = 19;
  if (at < text.size() && text[at] == '.') {
    ++at;
    const std::size_t first = at;
    while (at < text.size() && std::isdigit(static_cast<unsigned char>(text[at]))) ++at;
    if (at == first) return std::nullopt;
  }
  std::int64_t offset_s = 0;  // the zone's lead over UTC
  if (at < text.size() && text[at] == 'Z') {
    ++at;
  } else if (at < text.size() && (text[at] == '+' || text[at] == '-')) {
    const int zone_hours = digits(text, at + 1, 2), zone_minutes = digits(text, at + 4, 2);
    if (zone_hours < 0 || zone_hours > 14 || at + 3 >= text.size() || text[at + 3] != ':' ||
        zone_minutes < 0 || zone_minutes > 59)
      return std::nullopt;
    offset_s = (text[at] == '+' ? 1 : -1) * (zone_hours * 3600 + zone_minutes * 60);
    at += 6;
  }
  if (at != text.size()) return std::nullopt;
  const std::int64_t days = days_from_civil(year, static_cast<unsigned>(month), static_cast<unsigned>(day));
  return days * 86400 + hour * 3600 + minute * 60 + second - offset_s;
}

std::optional<PermissionsValidity> permissions_validity(const std::string& folder) {
  const std::string file = folder + "/permissions.p7s";
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  // A permissions document is a few kilobytes; more than a megabyte is not one slp reads.
  std::string text;
  text.resize(1 << 20);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  std::optional<PermissionsValidity> validity;
  const std::string_view all = text;
  for (std::size_t at = all.find("<validity>"); at != std::string_view::npos;
       at = all.find("<validity>", at + 1)) {
    const std::size_t end = all.find("</validity>", at);
    if (end == std::string_view::npos) break;
    const std::string_view block = all.substr(at, end - at);
    const auto before = element(block, "not_before");
    const auto after = element(block, "not_after");
    if (!before || !after) continue;
    const auto before_s = parse_date_time(*before);
    const auto after_s = parse_date_time(*after);
    if (!before_s || !after_s) continue;
    if (!validity) {
      validity = PermissionsValidity{file, *before_s, *after_s, std::string(*before), std::string(*after)};
      continue;
    }
    if (*before_s < validity->not_before_s) {
      validity->not_before_s = *before_s;
      validity->not_before = std::string(*before);
    }
    if (*after_s > validity->not_after_s) {
      validity->not_after_s = *after_s;
      validity->not_after = std::string(*after);
    }
  }
  return validity;
}

std::string utc_text(std::int64_t seconds) {
  // civil_from_days (H. Hinnant)
  const std::int64_t days = (seconds >= 0 ? seconds : seconds - 86399) / 86400;
  const std::int64_t of_day = seconds - days * 86400;
  const std::int64_t z = days + 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned day = doy - (153 * mp + 2) / 5 + 1;
  const unsigned month = mp < 10 ? mp + 3 : mp - 9;
  const std::int64_t year = static_cast<std::int64_t>(yoe) + era * 400 + (month <= 2 ? 1 : 0);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02} UTC", year, month, day, of_day / 3600,
                     of_day / 60 % 60, of_day % 60);
}

std::int64_t seconds_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string permissions_problem(const PermissionsValidity& validity, std::int64_t now_s) {
  if (now_s >= validity.not_after_s) {
    return fmt::format("the permissions document {} expired at {} (its not_after; now {})", validity.file,
                       validity.not_after, utc_text(now_s));
  }
  if (now_s < validity.not_before_s) {
    return fmt::format("the permissions document {} is not valid before {} (its not_before; now {})",
                       validity.file, validity.not_before, utc_text(now_s));
  }
  return {};
}

}  // namespace slp
