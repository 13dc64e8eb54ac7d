#pragma once
// The ParameterHandler plumbing a component's parse_parameters() needs: list values, and the
// InputError that names the file, the parameter and what is valid.
#include <filesystem>
#include <string>
#include <vector>

namespace softgrains
{
/// The values of a comma-separated list of doubles (already checked by its pattern).
std::vector<double> doubles(const std::string &list);

/// Throws InputError("<file>: <where>: <what>"), where = "subsection S, parameter 'P'".
[[noreturn]] void invalid(const std::string &file, const std::string &where, const std::string &what);

/// The values of a list parameter must increase strictly, and be > 0 if `positive`.
void check_increasing(const std::string &file, const std::string &where, const std::vector<double> &values, bool positive);

/// Whether `path` exists. A path the system cannot even look up (a component over 255
/// characters, a loop of links, no permission) is the user's error, named with its parameter.
bool exists_or_invalid(const std::string &file, const std::string &where, const std::filesystem::path &path);
} // namespace softgrains
