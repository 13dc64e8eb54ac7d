// The softgrains executable: a launcher without deal.II. It blocks SIGINT and SIGTERM, then loads
// the program (libsoftgrains_app.so, app/main.cc) and runs it; the program installs its handlers
// and unblocks the signals, so one that arrived meanwhile is taken as an interrupt (the run stops
// cleanly, exit 130). Linked directly, the ~200 libraries deal.II brings took 0.2-0.5 s to load
// before main() could install anything, and a signal in that time killed the run silently.
#include <climits>
#include <csignal>
#include <cstdio>
#include <dlfcn.h>
#include <string>
#include <unistd.h>

int main(int argc, char **argv)
{
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, nullptr);

  char          exe[PATH_MAX];
  const ssize_t n   = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string   dir = n > 0 ? std::string(exe, std::size_t(n)) : std::string(argv[0]);
  dir               = dir.substr(0, dir.find_last_of('/') + 1);
  // Build tree: beside the executable; installed: PREFIX/<libdir>/softgrains.
  std::string tried;
  void       *lib = nullptr;
  for (const std::string &path : {dir + "libsoftgrains_app.so", dir + SOFTGRAINS_APP_RELDIR "/libsoftgrains_app.so"})
    {
      lib = dlopen(path.c_str(), RTLD_NOW);
      if (lib)
        break;
      tried += "\n  " + path + ": " + dlerror();
    }
  if (!lib)
    {
      std::fprintf(stderr, "softgrains: internal error: cannot load the program library:%s\n", tried.c_str());
      return 4;
    }
  using Main     = int (*)(int, char **);
  const Main run = reinterpret_cast<Main>(dlsym(lib, "softgrains_main"));
  if (!run)
    {
      std::fprintf(stderr, "softgrains: internal error: %s\n", dlerror());
      return 4;
    }
  return run(argc, argv);
}
