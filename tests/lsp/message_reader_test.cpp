// The base protocol's frames (lsp/message_reader.hpp): whole bodies, and every kind of broken
// header answered for and stepped over, so that the message after it is read.

#include "lsp/message_reader.hpp"

#include <sstream>
#include <string>

#include <catch2/catch.hpp>

namespace slp::lsp {
namespace {

using Kind = ReadMessage::Kind;

TEST_CASE("framed bodies are read one at a time, then the end", "[lsp-reader]") {
  std::istringstream in(frame("{\"a\":1}") + frame("{}"));
  MessageReader reader(in);
  ReadMessage first = reader.next();
  CHECK(first.kind == Kind::message);
  CHECK(first.body == "{\"a\":1}");
  CHECK(reader.next().body == "{}");
  CHECK(reader.next().kind == Kind::end);
}

TEST_CASE("header names are case-insensitive, other fields ignored, a lone LF taken", "[lsp-reader]") {
  std::istringstream in(
      "content-length: 2\nContent-Type: application/vscode-jsonrpc; charset=utf-8\r\n\r\n{}");
  MessageReader reader(in);
  ReadMessage m = reader.next();
  CHECK(m.kind == Kind::message);
  CHECK(m.body == "{}");
}

TEST_CASE("a header without a length is malformed and the next message is still read", "[lsp-reader]") {
  std::istringstream in("Content-Type: x\r\n\r\n{\"lost\":1}\r\n" + frame("{\"b\":2}"));
  MessageReader reader(in);
  ReadMessage bad = reader.next();
  CHECK(bad.kind == Kind::malformed);
  CHECK(bad.error == "the message header has no Content-Length");
  ReadMessage good = reader.next();
  CHECK(good.kind == Kind::message);
  CHECK(good.body == "{\"b\":2}");
}

TEST_CASE("a length that is no number is malformed", "[lsp-reader]") {
  for (const std::string length : {"-1", "12x", "", "99999999999999999999999"}) {
    std::istringstream in("Content-Length: " + length + "\r\n\r\n{}" + frame("[]"));
    MessageReader reader(in);
    ReadMessage bad = reader.next();
    CHECK(bad.kind == Kind::malformed);
    CHECK(bad.error.find("is no byte count") != std::string::npos);
    CHECK(reader.next().body == "[]");
  }
}

TEST_CASE("two different lengths are malformed", "[lsp-reader]") {
  std::istringstream in("Content-Length: 2\r\nContent-Length: 3\r\n\r\n{}");
  MessageReader reader(in);
  CHECK(reader.next().error == "the header gives two different Content-Lengths");
}

TEST_CASE("an over-long header line is malformed without holding it", "[lsp-reader]") {
  std::istringstream in("X-Junk: " + std::string(100000, 'j') + "\r\nContent-Length: 2\r\n\r\n{}" +
                        frame("{}"));
  MessageReader reader(in);
  ReadMessage bad = reader.next();
  CHECK(bad.kind == Kind::malformed);
  CHECK(bad.error == "a header line is longer than 1024 bytes");
  CHECK(reader.next().kind == Kind::message);
}

TEST_CASE("an over-long header line at the end of the stream is said as such", "[lsp-reader]") {
  std::istringstream in("X-Junk: " + std::string(5000, 'j'));
  MessageReader reader(in);
  CHECK(reader.next().error == "a header line is longer than 1024 bytes");
  CHECK(reader.next().kind == Kind::end);
}

TEST_CASE("a body over the limit is dropped and the reader stays in step", "[lsp-reader]") {
  std::istringstream in(frame(std::string(5000, 'x')) + frame("{}"));
  MessageReader reader(in, 4096);
  ReadMessage big = reader.next();
  CHECK(big.kind == Kind::too_large);
  CHECK(big.body_length == 5000);
  CHECK(big.error == "a message of 5000 bytes is over the limit of 4096 bytes");
  CHECK(big.body.empty());
  ReadMessage next = reader.next();
  CHECK(next.kind == Kind::message);
  CHECK(next.body == "{}");
}

TEST_CASE("a body cut short by the end of the stream is malformed", "[lsp-reader]") {
  std::istringstream in("Content-Length: 10\r\n\r\n{}");
  MessageReader reader(in);
  ReadMessage cut = reader.next();
  CHECK(cut.kind == Kind::malformed);
  CHECK(cut.error == "the stream ended after 2 of the body's 10 bytes");
  CHECK(reader.next().kind == Kind::end);
}

TEST_CASE("a header cut short by the end of the stream is malformed", "[lsp-reader]") {
  std::istringstream in("Content-Length: 10\r\n");
  MessageReader reader(in);
  CHECK(reader.next().error == "the stream ended inside a message header");
  CHECK(reader.next().kind == Kind::end);
}

}  // namespace
}  // namespace slp::lsp
