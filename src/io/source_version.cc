// The source this binary was built from; the header is written by cmake/source_version.cmake at
// every build. Its own translation unit, so a new commit recompiles only this file.
#include <softgrains/io/atomic_file.h>
#include <softgrains_source_version.h>

namespace softgrains
{
std::string source_version()
{
  return SOFTGRAINS_SOURCE_VERSION;
}
} // namespace softgrains
