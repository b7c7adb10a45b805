// Fuzz target: the language server's input as `slp lsp` reads it (lsp/message_reader.hpp): the
// bytes framed or not, each message read as JSON-RPC and handled by a server that an initialize
// at the start of each input has set up, so that documents opened are checked and asked about.
// A message that could name a device file (`/dev/stdin` in a USE path would wait for input) is
// left out: one whose JSON, decoded, holds `dev`, `proc`, `sys`, `fd` in any case, or a `%` (a
// URI's escape).

#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "lsp/message_reader.hpp"
#include "lsp/server.hpp"

namespace {

bool may_name_a_device(const std::string& body) {
  std::string text = body;
  try {
    text = nlohmann::json::parse(body).dump();
  } catch (const nlohmann::json::exception&) {
  }
  for (char& c : text) c = c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
  for (const std::string_view word : {"dev", "proc", "sys", "fd", "%"}) {
    if (text.find(word) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slp::lsp;
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  // A small limit, so that the fuzzer reaches the dropping of a body over it.
  MessageReader reader(in, 2048);
  Server server("fuzz");
  (void)server.handle(R"({"jsonrpc":"2.0","id":0,"method":"initialize","params":{"capabilities":{}}})");
  for (ReadMessage m = reader.next(); m.kind != ReadMessage::Kind::end; m = reader.next()) {
    if (m.kind != ReadMessage::Kind::message) {
      (void)server.refuse_frame(error_code::parse_error, m.error);
      continue;
    }
    if (may_name_a_device(m.body)) continue;
    for (const std::string& body : server.handle(m.body)) (void)frame(body);
    if (server.exit_requested()) break;
  }
  return 0;
}
