#pragma once
// The whole content of a file (binary-safe), for tests that compare or search outputs.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

inline std::string file_text(const std::filesystem::path &f)
{
  std::ifstream      in(f, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
