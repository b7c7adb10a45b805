// file: URIs and paths (lsp/uri.hpp).

#include "lsp/uri.hpp"

#include <catch2/catch.hpp>

namespace slp::lsp {
namespace {

TEST_CASE("a file URI names its path, percent-decoded", "[lsp-uri]") {
  CHECK(path_of_uri("file:///home/a%20b/p.slp") == std::filesystem::path("/home/a b/p.slp"));
  CHECK(path_of_uri("file://localhost/p.slp") == std::filesystem::path("/p.slp"));
  CHECK(path_of_uri("FILE:///x/L%C3%A4nge.slp") == std::filesystem::path("/x/L\xC3\xA4nge.slp"));
}

TEST_CASE("other schemes, hosts and bad escapes name no path", "[lsp-uri]") {
  CHECK_FALSE(path_of_uri("untitled:Untitled-1"));
  CHECK_FALSE(path_of_uri("file://server/share/p.slp"));
  CHECK_FALSE(path_of_uri("file:///p%2"));
  CHECK_FALSE(path_of_uri("file:///p%zz"));
  CHECK_FALSE(path_of_uri("file:///p%00q"));
  CHECK_FALSE(path_of_uri("file:"));
}

TEST_CASE("a path's URI encodes what is not unreserved and reads back", "[lsp-uri]") {
  const std::filesystem::path path("/home/a b/L\xC3\xA4nge#1.slp");
  CHECK(uri_of_path(path) == "file:///home/a%20b/L%C3%A4nge%231.slp");
  CHECK(path_of_uri(uri_of_path(path)) == path);
}

}  // namespace
}  // namespace slp::lsp
