// The softgrains executable: a launcher without deal.II (and without the C++ library: it only
// needs libc, so it reaches main() within about a millisecond). It blocks SIGINT and SIGTERM,
// then loads the program (libsoftgrains_app.so, app/main.cc) and runs it; the program installs
// its handlers and unblocks the signals, so one that arrived meanwhile is taken as an interrupt
// (the run stops cleanly, exit 130). Linked directly, the ~200 libraries deal.II brings took
// 0.2-0.5 s to load before main() could install anything, and a signal in that time killed the
// run silently.
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <dlfcn.h>
#include <unistd.h>

int main(int argc, char **argv)
{
  sigset_t block;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigprocmask(SIG_BLOCK, &block, nullptr);

  // The folder of this executable; the library is beside it (build tree) or in
  // PREFIX/<libdir>/softgrains (installed).
  char          dir[PATH_MAX] = "";
  const ssize_t n             = readlink("/proc/self/exe", dir, sizeof dir - 1);
  if (n > 0)
    {
      dir[n]            = '\0';
      char *slash = std::strrchr(dir, '/');
      if (slash)
        slash[1] = '\0';
      else
        dir[0] = '\0';
    }
  const char *where[2] = {"", SOFTGRAINS_APP_RELDIR "/"};
  void       *lib      = nullptr;
  char        path[2 * PATH_MAX], errors[4 * PATH_MAX] = "";
  for (const char *w : where)
    {
      std::snprintf(path, sizeof path, "%s%slibsoftgrains_app.so", dir, w);
      lib = dlopen(path, RTLD_NOW | RTLD_GLOBAL); // global: Open MPI's plugins resolve libmpi's symbols
      if (lib)
        break;
      const std::size_t used = std::strlen(errors);
      std::snprintf(errors + used, sizeof errors - used, "\n  %s: %s", path, dlerror());
    }
  if (!lib)
    {
      std::fprintf(stderr, "softgrains: internal error: cannot load the program library:%s\n", errors);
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
