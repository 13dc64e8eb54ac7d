// softgrains: runs the study a .prm file describes.
//   softgrains case.prm [--set Subsection/Name=value ...] [--resume]   run it (with overrides;
//                              --resume continues an interrupted compaction from its checkpoint)
//   softgrains --print-parameters  every parameter with default, allowed values, documentation
//   softgrains --version           the git commit the binary was built from
#include <softgrains/drivers/case_runner.h>
#include <softgrains/io/atomic_file.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char **argv)
{
  using namespace softgrains;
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
      std::cerr << "usage: softgrains <case.prm> [--set Subsection/Name=value ...] [--resume]\n"
                   "       softgrains --print-parameters\n"
                   "       softgrains --version\n";
      return 2;
    }
  try
    {
      return run_case(read_parameters(argv[1], overrides), resume);
    }
  catch (const Interrupted &e)
    {
      std::cerr << "softgrains: " << e.what() << "\n  to continue: softgrains " << argv[1]
                << " [the same --set options] --resume\n";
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
  catch (const std::exception &e)
    {
      std::cerr << "softgrains: error: " << e.what() << "\n";
      return 4;
    }
}
