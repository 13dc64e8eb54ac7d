// softgrains: runs the study a .prm file describes (loaded and started by app/launcher.cc).
//   softgrains case.prm [--set Subsection/Name=value ...] [--resume]   run it (with overrides;
//                              --resume continues an interrupted compaction or sphere run from its
//                              checkpoint)
//   softgrains --print-parameters  every parameter with default, allowed values, documentation
//   softgrains --version           the git commit the binary was built from
//   softgrains --help              this usage
// Exit codes: 0 done; 1 input error (the message names the file, the parameter and what is
// valid); 2 bad command line; 3 the run stopped (numerical failure, out of memory, an output
// that cannot be written); 130 interrupted (SIGINT/SIGTERM, after the checkpoint); 4 an
// internal error (a bug: please report it with the message).
#include <softgrains/core/parallel.h>
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/io/checkpoint.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>

#include <mpi.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace
{
const char *usage_text = "usage: softgrains <case.prm> [--set Subsection/Name=value ...] [--resume]\n"
                         "       softgrains --print-parameters\n"
                         "       softgrains --version\n"
                         "       softgrains --help\n"
                         "exit codes: 0 done, 1 input error, 2 bad command line, 3 run stopped (numerical failure, "
                         "out of memory, output not writable), 130 interrupted, 4 internal error\n";
/// MPI for a start by mpirun or a batch system's launcher (Open MPI, PMI and PMIx set these);
/// a plain start stays one process without MPI (core/parallel.h), as before.
bool started_by_mpi_launcher()
{
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

struct MpiSession
{
  bool on = false;
  MpiSession(int &argc, char **&argv)
  {
    if (!started_by_mpi_launcher())
      return;
    int provided = 0; // OpenMP threads inside a process; only the main thread calls MPI
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    on = true;
  }
  ~MpiSession()
  {
    softgrains::parallel::run_before_finalize(); // PETSc, if a grain used it
    if (on)
      MPI_Finalize();
  }
};

/// Discards what is written to it: std::cout of the processes other than the root.
class NullBuffer : public std::streambuf
{
protected:
  int overflow(int c) override { return c; }
};
} // namespace

namespace
{
int run_program(int argc, char **argv);
}

/// Called by the launcher (app/launcher.cc) with SIGINT and SIGTERM blocked.
extern "C" int softgrains_main(int argc, char **argv)
{
  using namespace softgrains;
  MpiSession         mpi(argc, argv);
  static NullBuffer  quiet;
  std::ostringstream errors; // another process's messages, printed only if it fails
  std::streambuf    *cerr_buffer = std::cerr.rdbuf();
  if (!parallel::is_root())
    {
      std::cout.rdbuf(&quiet); // the root prints the progress and the results
      std::cerr.rdbuf(errors.rdbuf());
    }
  const int code = run_program(argc, argv);
  std::cerr.rdbuf(cerr_buffer);
  if (code != 0 && code != 130 && !parallel::is_root() && !errors.str().empty()) // 130: the root says it
    std::cerr << "softgrains (process " << parallel::rank() << " of " << parallel::size() << "): " << errors.str();
  // A failure only some processes saw (an output error is the root's alone) would leave the
  // others waiting in the next exchange: the job stops as a whole, with this exit code. An
  // interrupt (130) is agreed by all (interrupt_requested), and they stop together.
  if (code != 0 && code != 130 && parallel::size() > 1)
    {
      std::cerr.flush();
      parallel::abort_all(code);
    }
  return code;
}

namespace
{
int run_program(int argc, char **argv)
{
  using namespace softgrains;
  // First of all: a SIGINT/SIGTERM while the case is read or the scene built is seen by the run
  // (which then stops cleanly) instead of killing the process silently; one that arrived while
  // the libraries were loading is pending and reaches the handler now.
  install_interrupt_handlers();
  if (argc == 2 && (std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0))
    {
      std::cout << usage_text;
      return 0;
    }
  if (argc == 2 && std::strcmp(argv[1], "--version") == 0)
    {
      std::cout << "softgrains " << source_version() << "\n";
      return 0;
    }
  if (argc == 2 && std::strcmp(argv[1], "--print-parameters") == 0)
    {
      print_parameters(std::cout);
      return 0;
    }
  std::vector<std::string> overrides;
  bool                     usage = argc < 2 || argv[1][0] == '-', resume = false;
  for (int k = 2; k < argc && !usage; ++k)
    if (std::strcmp(argv[k], "--resume") == 0)
      resume = true;
    else if (std::strcmp(argv[k], "--set") != 0 || k + 1 >= argc)
      usage = true;
    else
      overrides.emplace_back(argv[++k]);
  if (usage)
    {
      std::cerr << usage_text;
      return 2;
    }
  std::string run_directory;
  try
    {
      const RunParameters p = read_parameters(argv[1], overrides);
      run_directory         = p.output_directory;
      return run_case(p, resume);
    }
  catch (const Interrupted &e)
    {
      std::cerr << "softgrains: " << e.what() << "\n";
      // A step dropped inside the contact solve (core/interrupt.h) leaves the last checkpoint, if
      // the run has written one: the hint only when there is one to resume.
      namespace fs = std::filesystem;
      if (e.resumable() && (fs::exists(checkpoint_path(run_directory)) || fs::exists(preparation_checkpoint_path(run_directory))))
        std::cerr << "  to continue: softgrains " << argv[1] << " [the same --set options] --resume\n";
      return 130;
    }
  catch (const InputError &e)
    {
      std::cerr << "softgrains: input error: " << e.what() << "\n";
      return 1;
    }
  catch (const NumericalError &e)
    {
      std::cerr << "softgrains: stopped: " << e.what() << "\n";
      return 3;
    }
  catch (const OutputError &e)
    {
      std::cerr << "softgrains: stopped: " << e.what() << "\n";
      return 3;
    }
  catch (const std::filesystem::filesystem_error &e)
    {
      std::cerr << "softgrains: stopped: " << e.what() << "\n";
      return 3;
    }
  catch (const std::bad_alloc &)
    {
      std::cerr << "softgrains: stopped: out of memory (the case needs more memory than this machine gives it: fewer "
                   "grains or a coarser mesh)\n";
      return 3;
    }
  catch (const std::exception &e)
    {
      std::cerr << "softgrains: internal error (please report it with this message): " << e.what() << "\n";
      return 4;
    }
}
} // namespace
