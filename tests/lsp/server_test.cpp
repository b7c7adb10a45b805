// The language server (lsp/server.hpp) driven as a client drives it: the lifecycle, the errors
// that never end it, diagnostics after every open and change, and each request it answers.

#include "lsp/server.hpp"

#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "../language/scratch.hpp"
#include "lsp/analysis.hpp"
#include "lsp/message_reader.hpp"
#include "lsp/uri.hpp"

namespace slp::lsp {
namespace {

const std::string layup = std::string(SLP_FIXTURES_DIR) + "/layup";
// A program beside the lay-up cell's files (its USE lines resolve against its folder): the
// document need not exist on the disk, only its folder.
const std::string program_uri = uri_of_path(layup + "/lsp_test.slp");
const std::string program_text =
    "USE TASK \"layup.itask\"\n"
    "USE STATES \"layup.states\"\n"
    "USE POSITIONS \"layup.pos\"\n"
    "MOVE puma TO strat ACHIEVING 128 IN btow OF camra\n";

struct Client {
  Server server{"test"};
  int next_id = 1;

  std::vector<Json> send(const Json& message) {
    std::vector<Json> out;
    for (const std::string& body : server.handle(message.dump())) out.push_back(Json::parse(body));
    return out;
  }
  // The response to a request (the notifications before it dropped).
  Json request(const std::string& method, const Json& params) {
    const int id = next_id++;
    for (const Json& m : send({{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", params}})) {
      if (m.contains("id") && m["id"] == id) return m;
    }
    FAIL("no response to " << method);
    return nullptr;
  }
  std::vector<Json> notify(const std::string& method, const Json& params) {
    return send({{"jsonrpc", "2.0"}, {"method", method}, {"params", params}});
  }
  Json initialize(const Json& capabilities = Json::object()) {
    return request("initialize",
                   {{"processId", nullptr}, {"rootUri", nullptr}, {"capabilities", capabilities}});
  }
  // The diagnostics published for `uri` among `messages`.
  static Json diagnostics_for(const std::vector<Json>& messages, const std::string& uri) {
    for (const Json& m : messages) {
      if (m.value("method", "") == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri) {
        return m["params"]["diagnostics"];
      }
    }
    return nullptr;
  }
  std::vector<Json> open(const std::string& uri, const std::string& text) {
    return notify("textDocument/didOpen",
                  {{"textDocument", {{"uri", uri}, {"languageId", "slp"}, {"version", 1}, {"text", text}}}});
  }
};

Json position_params(const std::string& uri, int line, int character) {
  return {{"textDocument", {{"uri", uri}}}, {"position", {{"line", line}, {"character", character}}}};
}

TEST_CASE("initialize answers the capabilities, UTF-16 unless UTF-8 is offered", "[lsp-server]") {
  Client a;
  const Json result = a.initialize()["result"];
  CHECK(result["capabilities"]["positionEncoding"] == "utf-16");
  CHECK(result["capabilities"]["textDocumentSync"]["change"] == 2);
  CHECK(result["capabilities"]["hoverProvider"] == true);
  CHECK(result["serverInfo"]["name"] == "slp");
  Client b;
  CHECK(b.initialize({{"general",
                       {{"positionEncodings",
                         {"utf-16", "utf-8"}}}}})["result"]["capabilities"]["positionEncoding"] == "utf-8");
  Client c;
  CHECK(c.initialize({{"general",
                       {{"positionEncodings", {"utf-32"}}}}})["result"]["capabilities"]["positionEncoding"] ==
        "utf-32");
}

TEST_CASE("requests before initialize, after shutdown and of no method are errors", "[lsp-server]") {
  Client c;
  CHECK(c.request("textDocument/hover", position_params(program_uri, 0, 0))["error"]["code"] ==
        error_code::server_not_initialized);
  c.initialize();
  CHECK(c.request("initialize", Json::object())["error"]["code"] == error_code::invalid_request);
  const Json unknown = c.request("textDocument/rename", Json::object());
  CHECK(unknown["error"]["code"] == error_code::method_not_found);
  CHECK(unknown["error"]["message"] == "the server has no method `textDocument/rename`");
  CHECK(c.request("shutdown", nullptr)["result"].is_null());
  CHECK(c.request("textDocument/hover", position_params(program_uri, 0, 0))["error"]["code"] ==
        error_code::invalid_request);
  CHECK_FALSE(c.server.exit_requested());
  c.notify("exit", nullptr);
  CHECK(c.server.exit_requested());
  CHECK(c.server.exit_status() == 0);
}

TEST_CASE("exit without shutdown has status 1", "[lsp-server]") {
  Client c;
  c.initialize();
  c.notify("exit", nullptr);
  CHECK(c.server.exit_status() == 1);
}

TEST_CASE("requests for unopened documents and with broken params are errors", "[lsp-server]") {
  Client c;
  c.initialize();
  const Json unopened = c.request("textDocument/definition", position_params("file:///nowhere.slp", 0, 0));
  CHECK(unopened["error"]["code"] == error_code::invalid_params);
  CHECK(unopened["error"]["message"] ==
        "`file:///nowhere.slp` is not open (send textDocument/didOpen first)");
  CHECK(c.request("textDocument/hover", {{"textDocument", 3}})["error"]["code"] ==
        error_code::invalid_params);
  c.open(program_uri, program_text);
  const Json no_position = c.request("textDocument/hover", {{"textDocument", {{"uri", program_uri}}}});
  CHECK(no_position["error"]["code"] == error_code::invalid_params);
  // Notifications that cannot be understood are dropped, and the server goes on.
  CHECK(c.notify("textDocument/didOpen", {{"textDocument", 1}}).empty());
  CHECK(c.notify("textDocument/didOpen", {{"textDocument", {{"uri", "untitled:1"}, {"text", ""}}}}).empty());
  CHECK(c.request("textDocument/documentSymbol", {{"textDocument", {{"uri", program_uri}}}})
            .contains("result"));
}

TEST_CASE("didOpen publishes slp check's diagnostics at their places", "[lsp-server]") {
  Client c;
  c.initialize();
  const Json d = Client::diagnostics_for(c.open(program_uri, program_text), program_uri);
  REQUIRE(d.size() == 2);
  CHECK(d[0]["message"] == "unknown state `strat`; did you mean `START`?");
  CHECK(d[0]["severity"] == 1);
  CHECK(d[0]["range"] ==
        Json{{"start", {{"line", 3}, {"character", 13}}}, {"end", {{"line", 3}, {"character", 18}}}});
  CHECK(d[1]["message"] == "unknown sensor `camra`; did you mean `camera`?");
  CHECK(d[1]["range"]["start"] == Json{{"line", 3}, {"character", 44}});
}

// The cascade's state file as the disk holds it: START's departure has five components.
const std::string broken_states =
    "STACK ( 0.0 , 0.0 , 50.0 , 0.0 , 0.0 , 0.0 )\n( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n"
    "( 1.0 , 1.0 , 1.0 , 1.0 , 1.0 , 1.0 )\n\nSTART ( 0.0 , 0.0 , 20.0 , 0.0 , 0.0 )\n"
    "( 1.0 , 1.0 , 1.0 , 0.0 , 0.0 , 0.0 )\n( 0.1 , 1.0 , 1.0 , 1.0 , 1.0 , 1.0 )\n";

TEST_CASE("an open definition file shows its own errors, as the editor holds it", "[lsp-server]") {
  Client c;
  c.initialize();
  const std::string broken =
      uri_of_path(std::string(SLP_SOURCE_DIR) + "/tests/scripts/check/cascade/broken.states");
  const Json d = Client::diagnostics_for(c.open(broken, broken_states), broken);
  REQUIRE(d.size() == 1);
  CHECK(d[0]["message"] == "the departure vector of state `START` needs 6 components, this one has 5");
  CHECK(d[0]["severity"] == 1);
  CHECK(d[0]["range"]["start"] == Json{{"line", 4}, {"character", 6}});
  // Mended in the editor, not saved: no error (the disk's file still has it).
  const Json mended = Client::diagnostics_for(
      c.notify("textDocument/didChange",
               {{"textDocument", {{"uri", broken}, {"version", 2}}},
                {"contentChanges",
                 {{{"range",
                    {{"start", {{"line", 4}, {"character", 36}}}, {"end", {{"line", 4}, {"character", 36}}}}},
                   {"text", " , 0.0"}}}}}),
      broken);
  CHECK(mended.empty());
  const std::string clean = uri_of_path(layup + "/layup.states");
  CHECK_FALSE(Client::diagnostics_for(c.open(clean, "STACK"), clean).empty());  // the editor's text
}

TEST_CASE("a program is checked against the unsaved text of the definition files open", "[lsp-server]") {
  Client c;
  c.initialize();
  const std::string program = "USE STATES \"layup.states\"\nMOVE puma TO DRAFT\n";
  const Json before = Client::diagnostics_for(c.open(program_uri, program), program_uri);
  REQUIRE(before.size() == 1);
  CHECK(before[0]["message"] == "unknown state `DRAFT`");
  // The state file opened with a new state, not saved: the program is checked again against it.
  const std::string states_uri = uri_of_path(layup + "/layup.states");
  const std::string drafted =
      "DRAFT ( 0.0 , 0.0 , 10.0 , 0.0 , 0.0 , 0.0 )\n( 0.0 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0 )\n"
      "( 1.0 , 1.0 , 1.0 , 1.0 , 1.0 , 1.0 )\n";
  const std::vector<Json> opened = c.open(states_uri, drafted);
  CHECK(Client::diagnostics_for(opened, states_uri).empty());
  const Json after = Client::diagnostics_for(opened, program_uri);
  REQUIRE(after.size() == 1);  // known now: only the warning that it has no taught position
  CHECK(after[0]["severity"] == 2);
  CHECK(std::string(after[0]["message"]).rfind("state `DRAFT` has no taught position", 0) == 0);

  // Its hover quotes the editor's text.
  const std::string shown =
      c.request("textDocument/hover", position_params(program_uri, 1, 15))["result"]["contents"]["value"];
  CHECK(shown.find("DRAFT ( 0.0 , 0.0 , 10.0") != std::string::npos);
  // Closed without saving: the disk's file again, which has no DRAFT.
  const std::vector<Json> closed =
      c.notify("textDocument/didClose", {{"textDocument", {{"uri", states_uri}}}});
  const Json again = Client::diagnostics_for(closed, program_uri);
  REQUIRE(again.size() == 1);
  CHECK(again[0]["message"] == "unknown state `DRAFT`");
}

TEST_CASE("a sensor's or an actuator's own file shows its errors when open", "[lsp-server]") {
  Client c;
  c.initialize();
  const std::string sensor = uri_of_path(layup + "/draft.sen");  // need not exist on the disk
  const Json clean = Client::diagnostics_for(
      c.open(sensor,
             "camera, 83 , 10 , 2\nbtow, wtob\n(1,0,0) , (0,0,0)\n(-1,0,0) , (0,0,0)\n"
             "(0.1 , 0.0 , 0.0 , 0.0 , 0.0 , 0.0)\n"),
      sensor);
  CHECK(clean.empty());
  const Json broken = Client::diagnostics_for(
      c.open(sensor,
             "camera, 83 , 10 , 2\nbtow, wtob\n(1,0,0) , (0,0,0)\n(-1,0,0) , (0,0,0)\n"
             "(0.1 , 0.0 , 0.0 , 0.0 , 0.0)\n"),
      sensor);
  REQUIRE(broken.size() == 1);
  CHECK(broken[0]["severity"] == 1);
  CHECK(broken[0]["range"]["start"]["line"] == 4);
  const std::string actuator = uri_of_path(layup + "/draft.act");
  const Json act = Client::diagnostics_for(c.open(actuator, "puma, 80\n.2, .01\n.1\n"), actuator);
  REQUIRE_FALSE(act.empty());
  CHECK(act[0]["severity"] == 1);
  CHECK(Client::diagnostics_for(c.open(actuator, "puma, 80\n.2, .01\n.1, .005\n"), actuator).empty());
}

TEST_CASE("every change, incremental or whole, publishes the diagnostics again", "[lsp-server]") {
  Client c;
  c.initialize();
  c.open(program_uri, program_text);
  // Fix `strat` in place: one error is left.
  const Json fixed = Client::diagnostics_for(
      c.notify("textDocument/didChange",
               {{"textDocument", {{"uri", program_uri}, {"version", 2}}},
                {"contentChanges",
                 {{{"range",
                    {{"start", {{"line", 3}, {"character", 13}}}, {"end", {{"line", 3}, {"character", 18}}}}},
                   {"text", "START"}}}}}),
      program_uri);
  REQUIRE(fixed.size() == 1);
  CHECK(fixed[0]["message"] == "unknown sensor `camra`; did you mean `camera`?");
  // The whole text replaced: a syntax error.
  const Json whole = Client::diagnostics_for(
      c.notify("textDocument/didChange", {{"textDocument", {{"uri", program_uri}, {"version", 3}}},
                                          {"contentChanges", {{{"text", "MOVE\n"}}}}}),
      program_uri);
  REQUIRE(whole.size() >= 1);
  CHECK(whole[0]["severity"] == 1);
  CHECK(whole[0]["range"]["start"]["line"] == 0);
  // Closing clears them.
  CHECK(Client::diagnostics_for(c.notify("textDocument/didClose", {{"textDocument", {{"uri", program_uri}}}}),
                                program_uri)
            .empty());
}

TEST_CASE("columns after non-ASCII text count UTF-16 units, or bytes when UTF-8 was chosen", "[lsp-server]") {
  // `PRINT "ä😀"` then an unknown variable: `ä` is 1 unit (2 bytes), `😀` 2 units (4 bytes).
  const std::string text = "PRINT \"\xC3\xA4\xF0\x9F\x98\x80\", nothere\n";
  Client utf16;
  utf16.initialize();
  const Json a = Client::diagnostics_for(utf16.open(program_uri, text), program_uri);
  REQUIRE_FALSE(a.empty());
  CHECK(a[0]["range"]["start"]["character"] == 13);
  Client utf8;
  utf8.initialize({{"general", {{"positionEncodings", {"utf-8"}}}}});
  const Json b = Client::diagnostics_for(utf8.open(program_uri, text), program_uri);
  REQUIRE_FALSE(b.empty());
  CHECK(b[0]["range"]["start"]["character"] == 16);
  CHECK(a[0]["message"] == b[0]["message"]);
}

TEST_CASE("each did-you-mean is a quick fix that replaces the name", "[lsp-server]") {
  Client c;
  c.initialize();
  c.open(program_uri, program_text);
  const Json actions = c.request(
      "textDocument/codeAction",
      {{"textDocument", {{"uri", program_uri}}},
       {"range", {{"start", {{"line", 3}, {"character", 14}}}, {"end", {{"line", 3}, {"character", 14}}}}},
       {"context", {{"diagnostics", Json::array()}}}})["result"];
  REQUIRE(actions.size() == 1);
  CHECK(actions[0]["title"] == "Replace `strat` with `START`");
  CHECK(actions[0]["kind"] == "quickfix");
  const Json edit = actions[0]["edit"]["changes"][program_uri][0];
  CHECK(edit["newText"] == "START");
  CHECK(edit["range"]["start"] == Json{{"line", 3}, {"character", 13}});
}

TEST_CASE("completion offers what the statement wants there", "[lsp-server]") {
  Client c;
  c.initialize();
  c.open(program_uri, program_text + "MOVE puma TO S\nMOVE puma TO START ACHIEVING 1 IN b\n");
  std::vector<std::string> states;
  const Json after_to = c.request("textDocument/completion", position_params(program_uri, 4, 14));
  for (const Json& item : after_to["result"]) {
    states.push_back(item["label"]);
  }
  CHECK(states == std::vector<std::string>{"SAFE", "STACK", "START"});
  std::vector<std::string> attributes;
  const Json after_in = c.request("textDocument/completion", position_params(program_uri, 5, 35));
  for (const Json& item : after_in["result"]) {
    attributes.push_back(item["label"]);
  }
  CHECK(attributes == std::vector<std::string>{"btow"});
}

TEST_CASE("hover shows a definition as its file writes it", "[lsp-server]") {
  Client c;
  c.initialize();
  c.open(program_uri, "USE TASK \"layup.itask\"\nUSE STATES \"layup.states\"\nMOVE puma TO START\n");
  const Json state = c.request("textDocument/hover", position_params(program_uri, 2, 15))["result"];
  const std::string text = state["contents"]["value"];
  CHECK(text.rfind("**state** `START`", 0) == 0);
  CHECK(text.find("START ( 0.0 , 0.0 , 20.0 , 0.0 , 0.0 , 0.0 )") != std::string::npos);
  CHECK(state["range"] ==
        Json{{"start", {{"line", 2}, {"character", 13}}}, {"end", {{"line", 2}, {"character", 18}}}});
  const Json actuator = c.request("textDocument/hover", position_params(program_uri, 2, 6))["result"];
  CHECK(std::string(actuator["contents"]["value"]).rfind("**actuator** `puma`", 0) == 0);
  CHECK(c.request("textDocument/hover", position_params(program_uri, 2, 1))["result"].is_null());  // MOVE
}

TEST_CASE("hover with a learned model shows a state's pairs' K, v and u", "[lsp-server]") {
  const std::string text = "USE TASK \"layup.itask\"\nUSE STATES \"layup.states\"\nMOVE puma TO START\n";
  // A model of the lay-up cell with one pair: P = 1, u = 1, v = 2 in x: K = (1 + 1) / (1 + 1 + 2).
  const auto cell = analyze(layup + "/lsp_test.slp", text);
  REQUIRE(cell->checked.cell.task);
  LearnedModel model;
  model.task_fingerprint = fingerprint(*cell->checked.cell.task);
  model.states_fingerprint = fingerprint(*cell->checked.cell.states);
  LearnedModel::PairEntry pair;
  pair.state = "START";
  pair.actuator = "puma";
  pair.sensor = "camera";
  pair.cycles = 3;
  pair.filter.covariance = Vector6::Ones();
  pair.filter.system_noise = Vector6::Ones();
  pair.filter.measurement_noise = Vector6::Constant(2.0);
  pair.filter.mean_system_error = Vector6::Zero();
  model.pairs.push_back(pair);
  Scratch scratch("lsp-learned");
  const std::string file = (scratch.folder / "cell.model").string();
  write_learned_model_file(file, model);

  Client c;
  c.request("initialize",
            {{"capabilities", Json::object()}, {"initializationOptions", {{"learnedModel", file}}}});
  c.open(program_uri, text);
  const std::string shown =
      c.request("textDocument/hover", position_params(program_uri, 2, 15))["result"]["contents"]["value"];
  CHECK(
      shown.find(
          "- pair (START, camera), 3 cycles: K = (0.5, 0.5, 0.5, 0.5, 0.5, 0.5), v = (2, 2, 2, 2, 2, 2), u = "
          "(1, 1, 1, 1, 1, 1)") != std::string::npos);
  // The same model for another cell: not shown.
  c.notify("textDocument/didChange", {{"textDocument", {{"uri", program_uri}, {"version", 2}}},
                                      {"contentChanges",
                                       {{{"text",
                                          "USE TASK \"layup_exact.itask\"\nUSE STATES "
                                          "\"layup_exact.states\"\nMOVE puma TO START\n"}}}}});
  const std::string other =
      c.request("textDocument/hover", position_params(program_uri, 2, 15))["result"]["contents"]["value"];
  CHECK(other.find("learned: not shown: ") != std::string::npos);
  CHECK(other.find("K = ") == std::string::npos);
}

TEST_CASE("definition goes to the state's, the task's and the variable's lines", "[lsp-server]") {
  Client c;
  c.initialize();
  c.open(program_uri,
         "USE STATES \"layup.states\"\nUSE POSITIONS \"layup.pos\"\nTASK lay\n  LET n = 1\nEND TASK\n"
         "PERFORM lay\nPRINT n\nMOVE puma TO start\n");
  const Json state = c.request("textDocument/definition", position_params(program_uri, 7, 14))["result"];
  REQUIRE(state.size() == 2);  // the state file and the positions file
  CHECK(state[0]["uri"] == uri_of_path(layup + "/layup.states"));
  CHECK(state[0]["range"]["start"] == Json{{"line", 11}, {"character", 0}});
  CHECK(state[1]["uri"] == uri_of_path(layup + "/layup.pos"));
  const Json task = c.request("textDocument/definition", position_params(program_uri, 5, 9))["result"];
  REQUIRE(task.size() == 1);
  CHECK(task[0]["uri"] == program_uri);
  CHECK(task[0]["range"]["start"] == Json{{"line", 2}, {"character", 5}});
  const Json variable = c.request("textDocument/definition", position_params(program_uri, 6, 6))["result"];
  REQUIRE(variable.size() == 1);
  CHECK(variable[0]["range"]["start"] == Json{{"line", 3}, {"character", 6}});
}

TEST_CASE("hover and definition follow what the checks bound, not the word", "[lsp-server]") {
  Client c;
  c.initialize();
  // `start` the variable beside START the state; `Puma` in another case; a task's parameter `start`
  // shadowing the program's variable inside the task.
  c.open(program_uri,
         "USE TASK \"layup.itask\"\nUSE STATES \"layup.states\"\nLET start = 2\nMOVE Puma TO START\n"
         "PRINT start\nTASK show(start)\n  PRINT start\nEND TASK\nPERFORM show(1)\n");
  const Json variable = c.request("textDocument/definition", position_params(program_uri, 4, 7))["result"];
  REQUIRE(variable.size() == 1);
  CHECK(variable[0]["uri"] == program_uri);
  CHECK(variable[0]["range"]["start"] == Json{{"line", 2}, {"character", 4}});  // the LET, not the state
  const Json parameter = c.request("textDocument/definition", position_params(program_uri, 6, 9))["result"];
  REQUIRE(parameter.size() == 1);
  CHECK(parameter[0]["range"]["start"] == Json{{"line", 5}, {"character", 10}});  // show's parameter
  const Json state = c.request("textDocument/definition", position_params(program_uri, 3, 15))["result"];
  REQUIRE(state.size() == 1);
  CHECK(state[0]["uri"] == uri_of_path(layup + "/layup.states"));
  const std::string variable_hover =
      c.request("textDocument/hover", position_params(program_uri, 4, 7))["result"]["contents"]["value"];
  CHECK(variable_hover.rfind("**variable** `start`", 0) == 0);
  const std::string actuator =
      c.request("textDocument/hover", position_params(program_uri, 3, 6))["result"]["contents"]["value"];
  CHECK(actuator.rfind("**actuator** `Puma`", 0) == 0);
  CHECK(actuator.find("puma 80") != std::string::npos);
  const Json to_puma = c.request("textDocument/definition", position_params(program_uri, 3, 6))["result"];
  REQUIRE(to_puma.size() == 1);
  CHECK(to_puma[0]["uri"] == uri_of_path(layup + "/layup.itask"));
  // The state's references leave the variable of the same word out.
  const Json refs =
      c.request("textDocument/references", {{"textDocument", {{"uri", program_uri}}},
                                            {"position", {{"line", 3}, {"character", 15}}},
                                            {"context", {{"includeDeclaration", false}}}})["result"];
  REQUIRE(refs.size() == 1);
  CHECK(refs[0]["range"]["start"] == Json{{"line", 3}, {"character", 13}});
}

TEST_CASE("references of a state are its uses, not in comments or strings", "[lsp-server]") {
  Client c;
  c.initialize();
  c.open(program_uri,
         "USE STATES \"layup.states\"\nMOVE puma TO START # START again\nPRINT \"START\"\nTEACH start AS "
         "(0,0,0,0,0,0)\n");
  const Json refs =
      c.request("textDocument/references", {{"textDocument", {{"uri", program_uri}}},
                                            {"position", {{"line", 1}, {"character", 15}}},
                                            {"context", {{"includeDeclaration", true}}}})["result"];
  REQUIRE(refs.size() == 3);
  CHECK(refs[0]["uri"] == uri_of_path(layup + "/layup.states"));
  CHECK(refs[1]["range"]["start"] == Json{{"line", 1}, {"character", 13}});
  CHECK(refs[2]["range"]["start"] == Json{{"line", 3}, {"character", 6}});
}

TEST_CASE("document symbols are the tasks and the states taught", "[lsp-server]") {
  Client c;
  c.initialize();
  c.open(program_uri, "TASK place(row)\n  PRINT row\nEND TASK\nTEACH here AS (0,0,0,0,0,0)\n");
  const Json symbols =
      c.request("textDocument/documentSymbol", {{"textDocument", {{"uri", program_uri}}}})["result"];
  REQUIRE(symbols.size() == 2);
  CHECK(symbols[0]["name"] == "place");
  CHECK(symbols[0]["kind"] == 12);
  CHECK(symbols[0]["children"][0]["name"] == "row");
  CHECK(symbols[1]["name"] == "here");
  CHECK(symbols[1]["detail"] == "TEACH");
}

TEST_CASE("serve answers broken frames and a 16 MiB document with errors and goes on", "[lsp-server]") {
  const auto message = [](const Json& m) { return frame(m.dump()); };
  std::string input =
      message({{"jsonrpc", "2.0"}, {"id", 1}, {"method", "initialize"}, {"params", Json::object()}});
  input += "Content-Length: x\r\n\r\n{}";
  input += frame("{not json");
  input += message(
      {{"jsonrpc", "2.0"},
       {"method", "textDocument/didOpen"},
       {"params",
        {{"textDocument", {{"uri", program_uri}, {"version", 1}, {"text", std::string(16u << 20, 'x')}}}}}});
  input += message({{"jsonrpc", "2.0"}, {"id", 2}, {"method", "shutdown"}});
  input += message({{"jsonrpc", "2.0"}, {"method", "exit"}});
  std::istringstream in(input);
  std::ostringstream out, log;
  CHECK(serve(in, out, log) == 0);
  std::istringstream answers(out.str());
  MessageReader reader(answers);
  std::vector<Json> got;
  for (ReadMessage m = reader.next(); m.kind == ReadMessage::Kind::message; m = reader.next()) {
    got.push_back(Json::parse(m.body));
  }
  REQUIRE(got.size() == 5);
  CHECK(got[0]["id"] == 1);
  CHECK(got[1]["error"]["code"] == error_code::parse_error);
  CHECK(got[2]["error"]["code"] == error_code::parse_error);
  CHECK(got[3]["error"]["code"] == error_code::invalid_request);
  CHECK(std::string(got[3]["error"]["message"]).find("over the limit of 8388608 bytes") != std::string::npos);
  CHECK(got[4]["id"] == 2);
}

TEST_CASE("serve ends with status 1 when the input ends without exit", "[lsp-server]") {
  std::istringstream in(frame(R"({"jsonrpc":"2.0","id":1,"method":"initialize","params":{}})"));
  std::ostringstream out, log;
  CHECK(serve(in, out, log) == 1);
}

}  // namespace
}  // namespace slp::lsp
