// Reads a case with the installed library and prints what it describes.
#include <softgrains/io/parameters.h>

#include <iostream>

int main(int argc, char **argv)
{
  if (argc != 2)
    return 2;
  const softgrains::RunParameters p = softgrains::read_parameters(argv[1]);
  std::cout << "consumer: " << p.sample.n_grains << " grains, driver " << p.driver << "\n";
  return 0;
}
