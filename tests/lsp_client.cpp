// A scripted client of `slp lsp` (tests/CMakeLists.txt, lsp/equals-check): for every program given,
// the diagnostics the server publishes after didOpen are compared with those `slp check --format
// json` prints for it: the same messages, severities and places (line and column; the client
// offers UTF-32, whose columns are the characters `slp check` counts), and the same notes.
//
// The messages (initialize, a didOpen per program, shutdown, exit) are written to a file, the
// server reads it as its standard input, and its answers are read back from its standard output.
//
// Usage: lsp_client SLP_EXECUTABLE PROGRAM.slp...

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

std::string read_all(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string frame(const Json& message) {
  const std::string body = message.dump();
  return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

std::string uri_of(const fs::path& path) {
  std::string uri = "file://";
  for (const unsigned char c : path.string()) {
    const bool plain = std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/';
    if (plain) {
      uri += static_cast<char>(c);
    } else {
      char escape[4];
      std::snprintf(escape, sizeof escape, "%%%02X", c);
      uri += escape;
    }
  }
  return uri;
}

// One diagnostic or note as both sides can say it.
struct Item {
  int line = 0;
  int column = 0;
  std::string severity;
  std::string message;
  bool operator==(const Item&) const = default;
};

std::ostream& operator<<(std::ostream& out, const Item& i) {
  return out << i.line << ':' << i.column << ": " << i.severity << ": " << i.message;
}

std::string severity_of(int lsp) { return lsp == 1 ? "error" : lsp == 2 ? "warning" : "note"; }

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: lsp_client SLP_EXECUTABLE PROGRAM.slp...\n";
    return 2;
  }
  const fs::path slp = fs::absolute(argv[1]);
  std::vector<fs::path> programs;
  for (int i = 2; i < argc; ++i) programs.push_back(fs::absolute(argv[i]).lexically_normal());

  // What `slp check` says of each program named by its absolute path, as the server names it (a
  // message that names a definition file names it as the program's folder and the USE path).
  const fs::path scratch = fs::temp_directory_path() / ("slp-lsp-client-" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  std::map<std::string, std::vector<Item>> expected;  // by URI
  for (const fs::path& program : programs) {
    const fs::path out = scratch / "check.json";
    const std::string command = quoted(slp.string()) + " check --format json " + quoted(program.string()) +
                                " > " + quoted(out.string()) + " 2>/dev/null";
    (void)std::system(command.c_str());
    std::vector<Item>& items = expected[uri_of(program)];
    for (const Json& d : Json::parse(read_all(out))) {
      if (d["file"] != program.string()) continue;  // another file's: the server shows it there
      items.push_back({d["line"], d["column"], d["severity"], d["message"]});
      for (const Json& n : d.value("notes", Json::array())) {
        const bool here = n["file"] == program.string();
        items.push_back(
            {here ? n["line"].get<int>() : 0, here ? n["column"].get<int>() : 0, "note", n["message"]});
      }
    }
  }

  std::string input =
      frame({{"jsonrpc", "2.0"},
             {"id", 1},
             {"method", "initialize"},
             {"params", {{"capabilities", {{"general", {{"positionEncodings", {"utf-32"}}}}}}}}});
  for (const fs::path& program : programs) {
    input += frame({{"jsonrpc", "2.0"},
                    {"method", "textDocument/didOpen"},
                    {"params",
                     {{"textDocument",
                       {{"uri", uri_of(program)},
                        {"languageId", "slp"},
                        {"version", 1},
                        {"text", read_all(program)}}}}}});
  }
  input += frame({{"jsonrpc", "2.0"}, {"id", 2}, {"method", "shutdown"}});
  input += frame({{"jsonrpc", "2.0"}, {"method", "exit"}});
  std::ofstream(scratch / "in") << input;
  const std::string command = quoted(slp.string()) + " lsp < " + quoted((scratch / "in").string()) + " > " +
                              quoted((scratch / "out").string());
  const int status = std::system(command.c_str());
  const std::string output = read_all(scratch / "out");
  fs::remove_all(scratch);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "lsp_client: `slp lsp` ended with status " << status << "\n";
    return 1;
  }

  std::map<std::string, std::vector<Item>> got;
  std::size_t at = 0;
  bool utf32 = false;
  while (at < output.size()) {
    const std::size_t header_end = output.find("\r\n\r\n", at);
    if (header_end == std::string::npos || output.compare(at, 16, "Content-Length: ") != 0) {
      std::cerr << "lsp_client: the server's output is not framed at byte " << at << "\n";
      return 1;
    }
    const std::size_t length = std::stoul(output.substr(at + 16, header_end - at - 16));
    const Json message = Json::parse(output.substr(header_end + 4, length));
    at = header_end + 4 + length;
    if (message.contains("id") && message["id"] == 1) {
      utf32 = message["result"]["capabilities"]["positionEncoding"] == "utf-32";
    }
    if (message.value("method", "") != "textDocument/publishDiagnostics") continue;
    const std::string uri = message["params"]["uri"];
    if (!expected.count(uri)) continue;
    std::vector<Item>& items = got[uri];
    items.clear();
    for (const Json& d : message["params"]["diagnostics"]) {
      const Json& start = d["range"]["start"];
      items.push_back({start["line"].get<int>() + 1, start["character"].get<int>() + 1,
                       severity_of(d["severity"]), d["message"]});
      for (const Json& r : d.value("relatedInformation", Json::array())) {
        const bool here = r["location"]["uri"] == uri;
        const Json& p = r["location"]["range"]["start"];
        items.push_back({here ? p["line"].get<int>() + 1 : 0, here ? p["character"].get<int>() + 1 : 0,
                         "note", r["message"]});
      }
    }
  }
  if (!utf32) {
    std::cerr << "lsp_client: the server did not take the UTF-32 the client offered\n";
    return 1;
  }
  int failures = 0;
  std::size_t compared = 0;
  for (const auto& [uri, items] : expected) {
    if (got[uri] == items) {
      compared += items.size();
      continue;
    }
    ++failures;
    std::cerr << uri << ": the server's diagnostics differ from slp check's\n  slp check:\n";
    for (const Item& i : items) std::cerr << "    " << i << "\n";
    std::cerr << "  slp lsp:\n";
    for (const Item& i : got[uri]) std::cerr << "    " << i << "\n";
  }
  std::cout << "lsp_client: " << programs.size() << " programs, " << compared
            << " diagnostics and notes alike, " << failures << " programs differ\n";
  return failures == 0 ? 0 : 1;
}
