#include "bus/permissions.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <catch2/catch.hpp>

using namespace slp;

TEST_CASE("a permissions document's dates are read as DDS Security writes them, in UTC", "[bus]") {
  CHECK(parse_date_time("1970-01-01T00:00:00") == 0);
  CHECK(parse_date_time("2026-12-23T00:00:00") == 1797984000);
  CHECK(parse_date_time("2026-12-23T00:00:00Z") == 1797984000);
  CHECK(parse_date_time("2026-12-23T01:30:00+01:30") == 1797984000);
  CHECK(parse_date_time("2026-12-22T23:00:00.75-01:00") == 1797984000);
  CHECK(parse_date_time(" 2024-02-29T12:00:00 ") == 1709208000);  // a leap day
  CHECK_FALSE(parse_date_time("2026-12-23"));
  CHECK_FALSE(parse_date_time("2026-13-01T00:00:00"));
  CHECK_FALSE(parse_date_time("2026-12-23T00:00:00 UTC"));
  CHECK_FALSE(parse_date_time("2026-12-23T00:00:00+1"));
  CHECK(utc_text(1797984000) == "2026-12-23T00:00:00 UTC");
  CHECK(utc_text(1709208000) == "2024-02-29T12:00:00 UTC");
}

TEST_CASE("a permissions document outside its validity is told with its file and date", "[bus]") {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / "slp_permissions_test";
  std::filesystem::create_directories(folder);
  const std::string file = (folder / "permissions.p7s").string();
  // Two grants (clear-signed text, as tools/make-secure-cell writes it): the earliest not_before
  // and the latest not_after of them.
  std::ofstream(file) << "Content-Type: text/plain\n\n<permissions>\n"
                         "<grant name=\"a\"><validity><not_before>2026-12-20T00:00:00</not_before>"
                         "<not_after>2026-12-23T00:00:00</not_after></validity></grant>\n"
                         "<grant name=\"b\"><validity>\n  <not_before> 2026-12-21T00:00:00 </not_before>\n"
                         "  <not_after>2026-12-22T00:00:00</not_after>\n</validity></grant></permissions>\n";
  const auto validity = permissions_validity(folder.string());
  REQUIRE(validity);
  CHECK(validity->file == file);
  CHECK(validity->not_before == "2026-12-20T00:00:00");
  CHECK(validity->not_after == "2026-12-23T00:00:00");
  CHECK(permissions_problem(*validity, 1797984000 - 1).empty());
  CHECK(permissions_problem(*validity, 1797984000) ==
        "the permissions document " + file +
            " expired at 2026-12-23T00:00:00 (its not_after; now 2026-12-23T00:00:00 UTC)");
  CHECK(permissions_problem(*validity, 0) ==
        "the permissions document " + file +
            " is not valid before 2026-12-20T00:00:00 (its not_before; now 1970-01-01T00:00:00 UTC)");
  // No validity slp can read, or no file: DDS Security judges it alone.
  std::ofstream(file) << "<validity><not_before>soon</not_before><not_after>later</not_after></validity>";
  CHECK_FALSE(permissions_validity(folder.string()));
  std::filesystem::remove_all(folder);
  CHECK_FALSE(permissions_validity(folder.string()));
}
