#include "lsp/server.hpp"

#include <istream>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "lsp/features.hpp"
#include "lsp/message_reader.hpp"
#include "lsp/uri.hpp"

namespace slp::lsp {

namespace {

// An error a request is answered with.
struct RequestError : std::runtime_error {
  RequestError(int code, const std::string& message) : std::runtime_error(message), code(code) {}
  int code;
};

Position position_of(const Json& params) {
  const Json& p = params.at("position");
  return Position{p.at("line").get<std::size_t>(), p.at("character").get<std::size_t>()};
}

Range range_of(const Json& r) {
  return Range{
      {r.at("start").at("line").get<std::size_t>(), r.at("start").at("character").get<std::size_t>()},
      {r.at("end").at("line").get<std::size_t>(), r.at("end").at("character").get<std::size_t>()}};
}

std::string uri_in(const Json& params) {
  if (!params.is_object()) throw RequestError(error_code::invalid_params, "the params are no object");
  const auto document = params.find("textDocument");
  if (document == params.end() || !document->is_object() || !document->contains("uri") ||
      !(*document)["uri"].is_string()) {
    throw RequestError(error_code::invalid_params, "the params have no textDocument.uri");
  }
  return (*document)["uri"].get<std::string>();
}

std::filesystem::path path_for(const std::string& uri) {
  const auto path = path_of_uri(uri);
  if (!path || path->is_relative()) {
    throw RequestError(error_code::invalid_params,
                       fmt::format("`{}` is no file: URI of an absolute path", uri));
  }
  return *path;
}

}  // namespace

std::string Server::refuse_frame(int code, std::string_view error) const {
  return error_response(nullptr, code, error);
}

std::vector<std::string> Server::handle(std::string_view body) {
  std::vector<std::string> out;
  const Incoming in = read_incoming(body);
  switch (in.kind) {
    case Incoming::Kind::invalid:
      out.push_back(error_response(in.id, in.error_code, in.error));
      return out;
    case Incoming::Kind::response:
      return out;  // the server sends no requests, so expects no responses
    case Incoming::Kind::notification:
      try {
        notify(in.method, in.params, out);
      } catch (const std::exception&) {
        // A notification has no answer: one that cannot be understood is dropped (LSP 3.17).
      }
      return out;
    case Incoming::Kind::request:
      break;
  }
  try {
    Json result;
    if (in.method == "initialize") {
      if (initialized_) throw RequestError(error_code::invalid_request, "the server is initialized already");
      result = initialize(in.params);
      initialized_ = true;
    } else if (!initialized_) {
      throw RequestError(error_code::server_not_initialized,
                         "the server is not initialized (send `initialize` first)");
    } else if (shutdown_) {
      throw RequestError(error_code::invalid_request, "the server is shut down: only `exit` is understood");
    } else {
      result = request(in.method, in.params);
    }
    out.push_back(response(in.id, result));
  } catch (const RequestError& e) {
    out.push_back(error_response(in.id, e.code, e.what()));
  } catch (const Json::exception& e) {
    out.push_back(error_response(
        in.id, error_code::invalid_params,
        fmt::format("the params of `{}` are not as LSP 3.17 has them: {}", in.method,
                    std::string_view(e.what()).substr(std::string_view(e.what()).find(' ') + 1))));
  } catch (const std::bad_alloc&) {
    out.push_back(error_response(in.id, error_code::request_failed, "out of memory"));
  } catch (const std::exception& e) {
    out.push_back(error_response(in.id, error_code::internal_error, e.what()));
  }
  return out;
}

Json Server::initialize(const Json& params) {
  // UTF-16 unless the client offers UTF-8 (or UTF-32, whose columns are the characters `slp check`
  // counts); LSP 3.17, *positionEncodings*.
  if (params.is_object()) {
    const Json* encodings = nullptr;
    if (const auto c = params.find("capabilities"); c != params.end() && c->is_object()) {
      if (const auto g = c->find("general"); g != c->end() && g->is_object()) {
        if (const auto e = g->find("positionEncodings"); e != g->end() && e->is_array()) encodings = &*e;
      }
    }
    if (encodings) {
      const auto offered = [encodings](std::string_view name) {
        for (const Json& e : *encodings) {
          if (e.is_string() && e.get<std::string>() == name) return true;
        }
        return false;
      };
      if (offered("utf-8")) {
        encoding_ = PositionEncoding::utf8;
      } else if (offered("utf-32")) {
        encoding_ = PositionEncoding::utf32;
      }
    }
    // initializationOptions.learnedModel: a learned-model file whose K, v and u hovers show.
    if (const auto o = params.find("initializationOptions"); o != params.end() && o->is_object()) {
      if (const auto m = o->find("learnedModel"); m != o->end() && m->is_string()) {
        try {
          learned_model_ = read_learned_model_file(m->get<std::string>());
        } catch (const std::exception& e) {
          learned_model_error_ = e.what();
        }
      }
    }
  }
  Json capabilities{
      {"positionEncoding", std::string(encoding_name(encoding_))},
      {"textDocumentSync", {{"openClose", true}, {"change", 2}, {"save", true}}},  // 2: incremental
      {"codeActionProvider", {{"codeActionKinds", Json::array({"quickfix"})}}},
      {"completionProvider", {{"triggerCharacters", Json::array({" "})}}},
      {"hoverProvider", true},
      {"definitionProvider", true},
      {"referencesProvider", true},
      {"documentSymbolProvider", true}};
  return Json{{"capabilities", capabilities}, {"serverInfo", {{"name", "slp"}, {"version", version_}}}};
}

Server::OpenDocument& Server::document_of(const Json& params) {
  const std::string uri = uri_in(params);
  const auto it = documents_.find(uri);
  if (it == documents_.end()) {
    throw RequestError(error_code::invalid_params,
                       fmt::format("`{}` is not open (send textDocument/didOpen first)", uri));
  }
  if (!it->second.analysis) {  // its last check failed (out of memory)
    throw RequestError(error_code::request_failed, fmt::format("`{}` could not be checked", uri));
  }
  return it->second;
}

Json Server::request(const std::string& method, const Json& params) {
  if (method == "shutdown") {
    shutdown_ = true;
    return nullptr;
  }
  if (method == "textDocument/codeAction") {
    OpenDocument& d = document_of(params);
    return code_actions(*d.analysis, d.text, range_of(params.at("range")), encoding_);
  }
  if (method == "textDocument/completion") {
    OpenDocument& d = document_of(params);
    return completion(*d.analysis, d.text, position_of(params), encoding_);
  }
  if (method == "textDocument/hover") {
    OpenDocument& d = document_of(params);
    return hover(*d.analysis, d.text, position_of(params), encoding_,
                 learned_model_ ? &*learned_model_ : nullptr);
  }
  if (method == "textDocument/definition") {
    OpenDocument& d = document_of(params);
    return definition(*d.analysis, d.text, position_of(params), encoding_);
  }
  if (method == "textDocument/references") {
    OpenDocument& d = document_of(params);
    bool declaration = false;
    if (const auto c = params.find("context"); c != params.end() && c->is_object()) {
      declaration = c->value("includeDeclaration", false);
    }
    return references(*d.analysis, d.text, position_of(params), encoding_, declaration);
  }
  if (method == "textDocument/documentSymbol") {
    OpenDocument& d = document_of(params);
    return document_symbols(*d.analysis, encoding_);
  }
  throw RequestError(error_code::method_not_found, fmt::format("the server has no method `{}`", method));
}

void Server::notify(const std::string& method, const Json& params, std::vector<std::string>& out) {
  if (method == "exit") {
    exit_ = true;
    return;
  }
  if (!initialized_ || shutdown_) return;  // LSP 3.17: notifications before initialize are dropped
  if (method == "textDocument/didOpen") {
    const Json& item = params.at("textDocument");
    const std::string uri = item.at("uri").get<std::string>();
    path_for(uri);
    auto [it, added] = documents_.insert_or_assign(
        uri, OpenDocument{TextDocument(uri, item.at("text").get<std::string>(), item.value("version", 0LL)),
                          nullptr});
    const bool definition = track_definition(it->second, true);
    check(it->second, out);
    if (definition) check_others(&it->second, out);
  } else if (method == "textDocument/didChange") {
    const auto it = documents_.find(uri_in(params));
    if (it == documents_.end()) return;
    OpenDocument& d = it->second;
    for (const Json& change : params.at("contentChanges")) {
      const std::string text = change.at("text").get<std::string>();
      if (change.contains("range")) {
        d.text.replace(range_of(change.at("range")), text, encoding_);
      } else {
        d.text.replace_all(text);
      }
    }
    const Json& document = params.at("textDocument");
    if (const auto v = document.find("version"); v != document.end() && v->is_number()) {
      d.text.set_version(v->get<long long>());
    }
    const bool definition = track_definition(d, true);
    check(d, out);
    if (definition) check_others(&d, out);
  } else if (method == "textDocument/didClose") {
    const auto it = documents_.find(uri_in(params));
    if (it == documents_.end()) return;
    out.push_back(notification("textDocument/publishDiagnostics",
                               {{"uri", it->first}, {"diagnostics", Json::array()}}));
    const bool definition = track_definition(it->second, false);
    documents_.erase(it);
    if (definition) check_others(nullptr, out);  // against the file on the disk again
  } else if (method == "textDocument/didSave") {
    // A definition file saved changes what every open program is checked against (a file not open
    // here, written by another program, among them).
    check_others(nullptr, out);
  }
  // Other notifications (initialized, $/cancelRequest, $/setTrace, workspace/...) need nothing.
}

bool Server::track_definition(const OpenDocument& document, bool open) {
  const std::filesystem::path path = path_for(document.text.uri());
  if (!definition_file_kind(path)) return false;
  const std::string key = path.lexically_normal().string();
  if (open) {
    open_definitions_[key] = document.text.text();
  } else {
    open_definitions_.erase(key);
  }
  return true;
}

void Server::check_others(const OpenDocument* except, std::vector<std::string>& out) {
  for (auto& [uri, d] : documents_) {
    if (&d != except) check(d, out);
  }
}

void Server::check(OpenDocument& document, std::vector<std::string>& out) {
  const std::filesystem::path path = path_for(document.text.uri());
  const std::optional<std::string_view> kind = definition_file_kind(path);
  const std::optional<PartFile> part = part_file_kind(path);
  // The old check is dropped first: the new one reuses its memory (docs/performance.md).
  document.analysis.reset();
  if (kind) {
    document.analysis = analyze_definition_file(path, *kind, &open_definitions_);
  } else if (part) {
    document.analysis = analyze_part_file(path, *part, std::string(document.text.text()));
  } else {
    document.analysis = analyze(path, std::string(document.text.text()), &open_definitions_);
  }
  std::map<std::string, Json> by_uri = lsp_diagnostics(*document.analysis, encoding_);
  // A program publishes its own diagnostics, a definition file the notes at their places in it
  // (its own errors); under the document's URI as the client gave it. A USE file's error is shown
  // in that file when it is open, by that file's own check (docs/editors.md).
  const std::string own =
      kind || part ? uri_of_file(path.string()) : uri_of_file(*document.analysis->source->name());
  Json diagnostics = by_uri.count(own) ? std::move(by_uri[own]) : Json::array();
  out.push_back(notification("textDocument/publishDiagnostics", {{"uri", document.text.uri()},
                                                                 {"version", document.text.version()},
                                                                 {"diagnostics", std::move(diagnostics)}}));
}

int serve(std::istream& in, std::ostream& out, std::ostream& log, std::string version) {
  Server server(std::move(version));
  MessageReader reader(in);
  const auto send = [&out](const std::string& body) { out << frame(body) << std::flush; };
  while (true) {
    ReadMessage message = reader.next();
    switch (message.kind) {
      case ReadMessage::Kind::end:
        return 1;  // the client went away without `exit`
      case ReadMessage::Kind::malformed:
        log << "slp lsp: a malformed message: " << message.error << '\n';
        send(server.refuse_frame(error_code::parse_error, message.error));
        continue;
      case ReadMessage::Kind::too_large:
        log << "slp lsp: " << message.error << '\n';
        send(server.refuse_frame(error_code::invalid_request, message.error));
        continue;
      case ReadMessage::Kind::message:
        break;
    }
    for (const std::string& body : server.handle(message.body)) send(body);
    if (server.exit_requested()) return server.exit_status();
  }
}

}  // namespace slp::lsp
