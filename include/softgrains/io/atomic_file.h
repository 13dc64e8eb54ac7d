#pragma once
// Atomic writes: a file is written under a temporary name and renamed into place, so an
// interrupted run leaves the previous complete version, never a truncated one.
#include <string>

namespace softgrains
{
/// Writes `content` to `path` atomically (path.tmp, then rename). On a failed write (disk
/// full) the temporary is removed and OutputError thrown: path keeps its previous version.
void write_file_atomically(const std::string &path, const std::string &content);
/// The temporary name write_file_atomically uses; for writers that produce the file
/// themselves (HDF5): write to temporary_name(path), then commit_file(path).
std::string temporary_name(const std::string &path);
/// Renames temporary_name(path) to path; throws OutputError (and removes the temporary) if it
/// cannot.
void        commit_file(const std::string &path);
/// Removes temporary_name(path) if it exists (after a failed write).
void        discard_temporary(const std::string &path);
/// Removes path if it exists (a stale checkpoint). Under MPI only the root touches the run
/// folder (core/parallel.h), as with write_file_atomically.
void        remove_file(const std::string &path);
/// "hostname, CPU model, N cores" of this machine, for the records of timed runs.
std::string machine_description();
/// The folder that holds softgrains' shipped data (meshes/, scripts/, cases/): $SOFTGRAINS_DATA_DIR
/// if set; else <prefix>/share/softgrains beside an installed binary (<prefix>/bin/softgrains);
/// else the source folder the binary was built from. So an installed binary runs without the
/// source tree, and a build-tree binary uses its sources.
std::string data_directory();
/// The git commit of the source this binary was built from ("abc1234", or "abc1234 with
/// uncommitted changes"), for the records of runs.
std::string source_version();
} // namespace softgrains
