#pragma once
// The front end of parameter files: reads the deal.II .prm syntax (subsection / end / set /
// include, '#' comments, '\' continuation lines) line by line and hands each value to
// ParameterHandler::set(), instead of ParameterHandler::parse_input(). The reason is the
// messages and the failures deal.II's parser cannot avoid (docs/design.md, "Parameter files"):
// an include cycle recursed until the stack overflowed, a NUL byte cut a message short, a
// misspelt name was reported without its subsection or a suggestion, values were echoed whole,
// and doubles that underflow to subnormals passed the pattern and failed later with an
// assertion. Every error here is an InputError naming "file:line", the subsection, the
// parameter and what is valid.
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace softgrains
{
/// A value for a message: quoted, control bytes as \xNN, and cut to its first 60 characters
/// with the total length when longer (a 120 kB value is not echoed whole).
std::string quote_value(const std::string &value);

/// The closest of `candidates` to `name` (case-insensitive edit distance at most a third of its
/// length, at least 2), or "" when none is close.
std::string closest_name(const std::string &name, const std::vector<std::string> &candidates);

/// deal.II's stored form of a name (every character but [a-zA-Z0-9] as '_' and two hex
/// digits, as in its JSON listing) back to the name.
std::string demangle_prm_name(const std::string &mangled);

/// Reads `file` into prm (whose entries are declared), then the overrides
/// "Subsection/.../Name=value" (the command line's --set), each checked as a file's line.
/// include lines are resolved relative to the including file, then to the working directory
/// (deal.II's rule); an include cycle or a depth over 32 is an error.
void read_prm_file(dealii::ParameterHandler &prm, const std::string &file, const std::vector<std::string> &overrides = {});
} // namespace softgrains
