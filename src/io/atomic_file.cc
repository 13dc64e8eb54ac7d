#include <softgrains/io/atomic_file.h>
#include <softgrains/core/types.h>

#include <filesystem>
#include <fstream>
#include <thread>
#include <unistd.h>

namespace softgrains
{
std::string temporary_name(const std::string &path) { return path + ".tmp"; }

void commit_file(const std::string &path)
{
  std::error_code ec;
  std::filesystem::rename(temporary_name(path), path, ec);
  if (ec)
    throw std::runtime_error("cannot rename '" + temporary_name(path) + "' to '" + path + "': " + ec.message());
}

void write_file_atomically(const std::string &path, const std::string &content)
{
  {
    std::ofstream out(temporary_name(path), std::ios::binary | std::ios::trunc);
    out << content;
    out.flush();
    if (!out)
      throw std::runtime_error("cannot write '" + temporary_name(path) + "'");
  }
  commit_file(path);
}

std::string machine_description()
{
  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  std::string   cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0)
      {
        cpu = line.substr(line.find(':') + 2);
        break;
      }
  return std::string(host) + ", " + cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores";
}
} // namespace softgrains
