#include "lsp/json_rpc.hpp"

#include <algorithm>

#include <fmt/format.h>

namespace slp::lsp {

namespace {

Incoming invalid(int code, std::string message, Json id = nullptr) {
  Incoming in;
  in.kind = Incoming::Kind::invalid;
  in.error_code = code;
  in.error = std::move(message);
  in.id = std::move(id);
  return in;
}

// What a JSON error says, without nlohmann's `[json.exception.parse_error.101]` prefix.
std::string parse_error_words(const std::string& what) {
  const std::size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

// How deep the body's arrays and objects nest (outside strings); JSON's own syntax is the parser's.
std::size_t nesting_depth(std::string_view body) {
  std::size_t depth = 0;
  std::size_t deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < body.size(); ++i) {
    const char c = body[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

Incoming read_incoming(std::string_view body) {
  // The tree is copied and freed recursively: a body nested a million deep would overflow the stack.
  if (nesting_depth(body) > max_nesting_depth) {
    return invalid(error_code::invalid_request,
                   fmt::format("the message nests arrays and objects more than {} deep", max_nesting_depth));
  }
  Json message;
  try {
    message = Json::parse(body.begin(), body.end());
  } catch (const Json::parse_error& e) {
    return invalid(error_code::parse_error,
                   fmt::format("the message is no JSON: {}", parse_error_words(e.what())));
  }
  if (message.is_array()) {
    // Batches are JSON-RPC's, not LSP's (3.17 sends one message a frame).
    return invalid(error_code::invalid_request, "a batch (a JSON array of messages) is not supported");
  }
  if (!message.is_object()) return invalid(error_code::invalid_request, "the message is no JSON object");
  Json id = nullptr;
  bool has_id = false;
  if (const auto it = message.find("id"); it != message.end()) {
    if (!it->is_number_integer() && !it->is_string() && !it->is_null()) {
      return invalid(error_code::invalid_request, "the message's `id` is neither a number nor a string");
    }
    id = *it;
    has_id = !it->is_null();
  }
  const auto version = message.find("jsonrpc");
  if (version == message.end() || *version != "2.0") {
    return invalid(error_code::invalid_request, "the message has no `\"jsonrpc\": \"2.0\"`", id);
  }
  const auto method = message.find("method");
  if (method == message.end()) {
    if (has_id && (message.contains("result") || message.contains("error"))) {
      Incoming in;
      in.kind = Incoming::Kind::response;
      in.id = std::move(id);
      return in;
    }
    return invalid(error_code::invalid_request, "the message has no `method`", id);
  }
  if (!method->is_string())
    return invalid(error_code::invalid_request, "the message's `method` is no string", id);
  Incoming in;
  in.kind = has_id ? Incoming::Kind::request : Incoming::Kind::notification;
  in.id = std::move(id);
  in.method = method->get<std::string>();
  if (const auto params = message.find("params"); params != message.end()) {
    if (!params->is_object() && !params->is_array() && !params->is_null()) {
      return invalid(error_code::invalid_request, "the message's `params` is neither an object nor an array",
                     in.id);
    }
    in.params = *params;
  }
  return in;
}

std::string response(const Json& id, const Json& result) {
  return Json{{"jsonrpc", "2.0"}, {"id", id}, {"result", result}}.dump(-1, ' ', false,
                                                                       Json::error_handler_t::replace);
}

std::string error_response(const Json& id, int code, std::string_view message) {
  return Json{{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", std::string(message)}}}}
      .dump(-1, ' ', false, Json::error_handler_t::replace);
}

std::string notification(std::string_view method, const Json& params) {
  return Json{{"jsonrpc", "2.0"}, {"method", std::string(method)}, {"params", params}}.dump(
      -1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace slp::lsp
