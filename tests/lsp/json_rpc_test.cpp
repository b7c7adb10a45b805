// JSON-RPC 2.0 messages (lsp/json_rpc.hpp): what a body is, and the error a broken one gets.

#include "lsp/json_rpc.hpp"

#include <catch2/catch.hpp>

namespace slp::lsp {
namespace {

using Kind = Incoming::Kind;

TEST_CASE("requests, notifications and responses are told apart", "[lsp-json-rpc]") {
  Incoming r = read_incoming(R"({"jsonrpc":"2.0","id":7,"method":"initialize","params":{"x":1}})");
  CHECK(r.kind == Kind::request);
  CHECK(r.id == 7);
  CHECK(r.method == "initialize");
  CHECK(r.params["x"] == 1);
  Incoming s = read_incoming(R"({"jsonrpc":"2.0","id":"a","method":"shutdown"})");
  CHECK(s.kind == Kind::request);
  CHECK(s.id == "a");
  CHECK(s.params.is_null());
  CHECK(read_incoming(R"({"jsonrpc":"2.0","method":"exit"})").kind == Kind::notification);
  CHECK(read_incoming(R"({"jsonrpc":"2.0","id":1,"result":null})").kind == Kind::response);
}

TEST_CASE("a body that is no JSON is a parse error", "[lsp-json-rpc]") {
  Incoming in = read_incoming("{\"jsonrpc\":");
  CHECK(in.kind == Kind::invalid);
  CHECK(in.error_code == error_code::parse_error);
  CHECK(in.error.rfind("the message is no JSON: ", 0) == 0);
  CHECK(in.id.is_null());
}

TEST_CASE("JSON of the wrong shape is an invalid request, with its id when it has one", "[lsp-json-rpc]") {
  CHECK(read_incoming("[1]").error == "a batch (a JSON array of messages) is not supported");
  CHECK(read_incoming("3").error == "the message is no JSON object");
  CHECK(read_incoming(R"({"jsonrpc":"2.0","id":[1],"method":"x"})").error ==
        "the message's `id` is neither a number nor a string");
  Incoming old = read_incoming(R"({"jsonrpc":"1.0","id":4,"method":"x"})");
  CHECK(old.error_code == error_code::invalid_request);
  CHECK(old.error == "the message has no `\"jsonrpc\": \"2.0\"`");
  CHECK(old.id == 4);
  CHECK(read_incoming(R"({"jsonrpc":"2.0","id":4})").error == "the message has no `method`");
  CHECK(read_incoming(R"({"jsonrpc":"2.0","id":4,"method":5})").error ==
        "the message's `method` is no string");
  CHECK(read_incoming(R"({"jsonrpc":"2.0","id":4,"method":"m","params":3})").error ==
        "the message's `params` is neither an object nor an array");
}

TEST_CASE("a body nested too deep is refused before it is parsed", "[lsp-json-rpc]") {
  const std::size_t depth = 1000000;  // parsed and copied, it would overflow the stack
  const std::string deep = R"({"jsonrpc":"2.0","id":1,"method":"x","params":)" + std::string(depth, '[') +
                           std::string(depth, ']') + "}";
  Incoming in = read_incoming(deep);
  CHECK(in.kind == Kind::invalid);
  CHECK(in.error_code == error_code::invalid_request);
  CHECK(in.error == "the message nests arrays and objects more than 64 deep");
  // Brackets in strings are text, not nesting.
  const std::string text =
      R"({"jsonrpc":"2.0","method":"x","params":{"t":")" + std::string(1000, '[') + R"("}})";
  CHECK(read_incoming(text).kind == Kind::notification);
}

TEST_CASE("answers are JSON-RPC 2.0 bodies", "[lsp-json-rpc]") {
  CHECK(Json::parse(response(3, {{"a", 1}})) == Json{{"jsonrpc", "2.0"}, {"id", 3}, {"result", {{"a", 1}}}});
  CHECK(Json::parse(error_response(nullptr, -32700, "bad")) ==
        Json{{"jsonrpc", "2.0"}, {"id", nullptr}, {"error", {{"code", -32700}, {"message", "bad"}}}});
  CHECK(Json::parse(notification("m", Json::array())) ==
        Json{{"jsonrpc", "2.0"}, {"method", "m"}, {"params", Json::array()}});
}

}  // namespace
}  // namespace slp::lsp
