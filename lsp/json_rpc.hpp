#pragma once
// JSON-RPC 2.0 (jsonrpc.org/specification) as the Language Server Protocol uses it: a body is a
// request (method, id), a notification (method, no id) or a response (id, result or error). A body
// that is no JSON, or JSON of none of these shapes, is answered with the error the specification
// gives it and an `id` of null.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace slp::lsp {

using Json = nlohmann::json;

// The error codes of JSON-RPC 2.0 and of LSP 3.17 (*ErrorCodes*, *LSPErrorCodes*).
namespace error_code {
inline constexpr int parse_error = -32700;
inline constexpr int invalid_request = -32600;
inline constexpr int method_not_found = -32601;
inline constexpr int invalid_params = -32602;
inline constexpr int internal_error = -32603;
inline constexpr int server_not_initialized = -32002;
inline constexpr int request_failed = -32803;
}  // namespace error_code

struct Incoming {
  enum class Kind { request, notification, response, invalid };
  Kind kind = Kind::invalid;
  Json id;  // a number or a string for a request or response; null otherwise
  std::string method;
  Json params;  // an object, an array or null
  // For `invalid`: the error to answer with.
  int error_code = 0;
  std::string error;
};

// LSP's messages nest a few levels deep (a didChange's range: five); a body nested deeper than this
// is refused before it is parsed.
inline constexpr std::size_t max_nesting_depth = 64;

// Reads one message body.
Incoming read_incoming(std::string_view body);

// The bodies of the messages a server sends.
std::string response(const Json& id, const Json& result);
std::string error_response(const Json& id, int code, std::string_view message);
std::string notification(std::string_view method, const Json& params);

}  // namespace slp::lsp
