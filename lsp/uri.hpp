#pragma once
// `file:` URIs (RFC 8089) and the paths they name: the only scheme the server reads files for.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace slp::lsp {

// The path of a `file://` URI, percent-decoded (`file:///home/a%20b/p.slp` is `/home/a b/p.slp`);
// none for another scheme, a host other than empty or `localhost`, or a bad escape.
std::optional<std::filesystem::path> path_of_uri(std::string_view uri);

// The `file://` URI of an absolute path: every byte outside RFC 3986's unreserved characters and
// `/` percent-encoded.
std::string uri_of_path(const std::filesystem::path& path);

}  // namespace slp::lsp
