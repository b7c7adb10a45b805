#pragma once
// `slp lsp`: a language server (LSP 3.17) for SLP programs over a pair of streams (docs/editors.md).
// The server answers each message in turn: a request with its result or a JSON-RPC error, a
// notification with what it causes (diagnostics after didOpen and didChange). Nothing a client
// sends ends it but `exit`, or the end of its input.

#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "lsp/analysis.hpp"
#include "lsp/json_rpc.hpp"
#include "lsp/text_document.hpp"
#include "runtime/learned_model.hpp"

namespace slp::lsp {

class Server {
 public:
  explicit Server(std::string version = "") : version_(std::move(version)) {}

  // The bodies to send in answer to one message body, in order.
  std::vector<std::string> handle(std::string_view body);
  // The answer to a frame the reader could not read (a JSON-RPC error with a null id).
  std::string refuse_frame(int code, std::string_view error) const;

  bool exit_requested() const { return exit_; }
  // LSP 3.17, *exit*: 0 when a shutdown request came first, else 1.
  int exit_status() const { return shutdown_ ? 0 : 1; }
  PositionEncoding encoding() const { return encoding_; }

 private:
  struct OpenDocument {
    TextDocument text;
    std::unique_ptr<Analysis> analysis;  // a program's check, or a definition file's (analysis.hpp)
  };

  Json initialize(const Json& params);
  Json request(const std::string& method, const Json& params);
  void notify(const std::string& method, const Json& params, std::vector<std::string>& out);
  // Checks the document again and publishes its diagnostics.
  void check(OpenDocument& document, std::vector<std::string>& out);
  OpenDocument& document_of(const Json& params);

  std::string version_;
  bool initialized_ = false;
  bool shutdown_ = false;
  bool exit_ = false;
  PositionEncoding encoding_ = PositionEncoding::utf16;
  std::optional<LearnedModel> learned_model_;
  std::string learned_model_error_;
  std::map<std::string, OpenDocument> documents_;  // by URI
  // The definition files among them (an installed task, states, positions) by absolute, normal path:
  // the programs are checked against their text as it stands in the editor.
  OpenFiles open_definitions_;
  // Keeps open_definitions_ as `document` stands (`open`: false when it closes); true when it is a
  // definition file, whose change changes what the open programs are checked against.
  bool track_definition(const OpenDocument& document, bool open);
  // Checks every open document but `except` again.
  void check_others(const OpenDocument* except, std::vector<std::string>& out);
};

// Serves `in` until `exit` or its end; the frames go to `out`, a line per refused frame to `log`.
// Returns the exit status (Server::exit_status, 1 at the end of the input without `exit`).
int serve(std::istream& in, std::ostream& out, std::ostream& log, std::string version = "");

}  // namespace slp::lsp
