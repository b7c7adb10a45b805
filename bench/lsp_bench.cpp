// The language server's diagnostics after a change (issue 27, "Fast"): a program (a 10,000-line
// one from bench/generate_program, bench/lsp_bench.sh) opened in a server, then CHANGES incremental
// changes, each a character typed at the end of one line and taken back at the next change,
// walking through the program; each timed from the didChange handed to the server to the
// publishDiagnostics it answers with (the check of the whole program, its diagnostics in UTF-16
// positions, the JSON). Reports the median, the 90th percentile, the largest and the first, in ms of
// wall time and of the process's CPU time (which other work on a loaded machine disturbs less).
//
// Usage: lsp_bench PROGRAM.slp [CHANGES]   (default 50)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lsp/server.hpp"
#include "lsp/uri.hpp"

namespace {

double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) / 1e6;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace slp::lsp;
  if (argc < 2) {
    std::fprintf(stderr, "usage: lsp_bench PROGRAM.slp [CHANGES]\n");
    return 2;
  }
  const std::filesystem::path path = std::filesystem::absolute(argv[1]);
  const int changes = argc > 2 ? std::atoi(argv[2]) : 50;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string program = text.str();
  const std::size_t lines = static_cast<std::size_t>(std::count(program.begin(), program.end(), '\n'));
  const std::string uri = uri_of_path(path);

  Server server("bench");
  server.handle(R"({"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}})");
  const auto open_start = std::chrono::steady_clock::now();
  const auto opened = server.handle(
      Json{{"jsonrpc", "2.0"},
           {"method", "textDocument/didOpen"},
           {"params",
            {{"textDocument", {{"uri", uri}, {"languageId", "slp"}, {"version", 1}, {"text", program}}}}}}
          .dump());
  const double open_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - open_start).count();
  std::size_t diagnostics = 0;
  for (const std::string& body : opened) {
    const Json m = Json::parse(body);
    if (m.value("method", "") == "textDocument/publishDiagnostics")
      diagnostics += m["params"]["diagnostics"].size();
  }

  std::vector<double> ms;
  std::vector<double> cpu;
  for (int i = 0; i < changes; ++i) {
    // Line i * 97 (mod the lines) gets a blank at its end, and the previous change's blank goes.
    const std::size_t line = (static_cast<std::size_t>(i) * 97) % lines;
    const bool take_back = i % 2 == 1;
    const std::size_t at = take_back ? ((static_cast<std::size_t>(i - 1) * 97) % lines) : line;
    std::size_t start = 0;
    for (std::size_t n = 0; n < at; ++n) start = program.find('\n', start) + 1;
    const std::size_t length = program.find('\n', start) - start;  // ASCII: bytes are UTF-16 units
    Json change;
    if (take_back) {
      change = {{"range",
                 {{"start", {{"line", at}, {"character", length}}},
                  {"end", {{"line", at}, {"character", length + 1}}}}},
                {"text", ""}};
    } else {
      change = {{"range",
                 {{"start", {{"line", at}, {"character", length}}},
                  {"end", {{"line", at}, {"character", length}}}}},
                {"text", " "}};
    }
    const std::string body = Json{{"jsonrpc", "2.0"},
                                  {"method", "textDocument/didChange"},
                                  {"params",
                                   {{"textDocument", {{"uri", uri}, {"version", i + 2}}},
                                    {"contentChanges", Json::array({change})}}}}
                                 .dump();
    const auto start_time = std::chrono::steady_clock::now();
    const double start_cpu = cpu_ms();
    const auto out = server.handle(body);
    cpu.push_back(cpu_ms() - start_cpu);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_time).count());
    if (out.empty()) {
      std::fprintf(stderr, "lsp_bench: no diagnostics after change %d\n", i);
      return 1;
    }
  }
  if (ms.empty()) return 0;
  const double first = ms.front();
  const double first_cpu = cpu.front();
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  const auto at = [](const std::vector<double>& v, double q) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
  };
  std::printf(
      "lsp_bench: %zu lines, %zu bytes, %zu diagnostics; didOpen %.1f ms; %d changes: median %.1f ms, "
      "90th percentile %.1f ms, largest %.1f ms, first %.1f ms; CPU median %.1f ms, 90th percentile %.1f "
      "ms, largest %.1f ms, first %.1f ms\n",
      lines, program.size(), diagnostics, open_ms, changes, at(ms, 0.5), at(ms, 0.9), ms.back(), first,
      at(cpu, 0.5), at(cpu, 0.9), cpu.back(), first_cpu);
  return 0;
}
