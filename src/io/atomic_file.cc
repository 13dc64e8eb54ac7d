#include <softgrains/io/atomic_file.h>
#include <softgrains/core/parallel.h>
#include <softgrains/core/types.h>

#include <filesystem>
#include <fstream>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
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
    {
      discard_temporary(path);
      throw OutputError("cannot rename '" + temporary_name(path) + "' to '" + path + "': " + ec.message());
    }
}

void discard_temporary(const std::string &path)
{
  std::error_code ec;
  std::filesystem::remove(temporary_name(path), ec);
}

void remove_file(const std::string &path)
{
  if (!parallel::is_root())
    return;
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

void write_file_atomically(const std::string &path, const std::string &content)
{
  // Under MPI the processes hold the same state (core/parallel.h): the root writes every file.
  if (!parallel::is_root())
    return;
  // POSIX calls rather than a stream: a full disk shows as ENOSPC from write() or close(),
  // and then the temporary is removed (the previous complete file stays under its name).
  const std::string tmp = temporary_name(path);
  const int         fd  = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0)
    throw OutputError("cannot write '" + tmp + "': " + std::strerror(errno));
  std::size_t done = 0;
  int         err  = 0;
  while (done < content.size())
    {
      const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
      if (n < 0 && errno == EINTR)
        continue;
      if (n <= 0)
        {
          err = n < 0 ? errno : ENOSPC;
          break;
        }
      done += std::size_t(n);
    }
  if (::close(fd) != 0 && err == 0)
    err = errno;
  if (err != 0)
    {
      discard_temporary(path);
      throw OutputError("cannot write '" + tmp + "': " + std::strerror(err) + " (the previous '" + path +
                        "', if any, is kept)");
    }
  commit_file(path);
}

std::string data_directory()
{
  if (const char *env = std::getenv("SOFTGRAINS_DATA_DIR"); env && *env)
    return env;
  std::error_code             ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    {
      const std::filesystem::path share = exe.parent_path().parent_path() / "share" / "softgrains";
      if (std::filesystem::is_directory(share / "meshes", ec))
        return share.string();
    }
  return SOFTGRAINS_SOURCE_DIR;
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
