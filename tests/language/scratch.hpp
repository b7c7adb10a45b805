// A scratch folder of a test's own (its name and the process id, so parallel runs never share
// one), removed afterwards.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace slp {

struct Scratch {
  std::filesystem::path folder;
  explicit Scratch(const std::string& name)
      : folder(std::filesystem::temp_directory_path() /
               ("slp-test-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
  }
  ~Scratch() { std::filesystem::remove_all(folder); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  // Writes `text` to `file` in the folder; returns its path.
  std::string write(const std::string& file, const std::string& text) const {
    std::ofstream(folder / file) << text;
    return (folder / file).string();
  }
};

}  // namespace slp
