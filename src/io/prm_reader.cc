#include <softgrains/core/types.h>
#include <softgrains/io/prm_reader.h>

#include <deal.II/base/parameter_handler.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace softgrains
{
namespace
{
std::string trim(const std::string &x)
{
  const auto a = x.find_first_not_of(" \t\r"), b = x.find_last_not_of(" \t\r");
  return a == std::string::npos ? std::string() : x.substr(a, b - a + 1);
}

} // namespace

std::string demangle_prm_name(const std::string &s)
{
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s[i] == '_' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2])))
      {
        out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
        i += 2;
      }
    else
      out += s[i];
  return out;
}

namespace
{
/// The declared parameters, as a tree of subsections (read from deal.II's JSON listing).
struct Declared
{
  std::map<std::string, Declared>    subsections;
  std::map<std::string, std::string> entries; ///< name -> pattern description

  static Declared of(const dealii::ParameterHandler &prm)
  {
    std::stringstream json;
    prm.print_parameters(json, dealii::ParameterHandler::JSON);
    boost::property_tree::ptree tree;
    boost::property_tree::read_json(json, tree);
    Declared d;
    d.fill(tree);
    return d;
  }
  void fill(const boost::property_tree::ptree &node)
  {
    for (const auto &[key, child] : node)
      if (child.count("default_value"))
        entries[demangle_prm_name(key)] = child.get<std::string>("pattern_description", "");
      else
        subsections[demangle_prm_name(key)].fill(child);
  }
  std::vector<std::string> entry_names() const
  {
    std::vector<std::string> v;
    for (const auto &e : entries)
      v.push_back(e.first);
    return v;
  }
  std::vector<std::string> subsection_names() const
  {
    std::vector<std::string> v;
    for (const auto &e : subsections)
      v.push_back(e.first);
    return v;
  }
  /// Subsection paths ("A/B", "" = top level) that declare `name`.
  void find(const std::string &name, const std::string &here, std::vector<std::string> &where) const
  {
    if (entries.count(name))
      where.push_back(here);
    for (const auto &[s, sub] : subsections)
      sub.find(name, here.empty() ? s : here + "/" + s, where);
  }
};

/// Length of the valid UTF-8 sequence at s[i] (1 for ASCII), 0 if the bytes there are not one.
std::size_t utf8_length(const std::string &s, std::size_t i)
{
  const unsigned char c = s[i];
  const std::size_t   n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || i + n > s.size() || (n == 2 && c < 0xc2))
    return 0;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2)
      return 0;
  return n;
}

std::string lower(std::string s)
{
  for (char &c : s)
    c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::size_t edit_distance(const std::string &a, const std::string &b)
{
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    {
      cur[0] = i;
      for (std::size_t j = 1; j <= b.size(); ++j)
        cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      std::swap(prev, cur);
    }
  return prev[b.size()];
}

std::string where_text(const std::vector<std::string> &path)
{
  if (path.empty())
    return "the top level";
  std::string s = "subsection ";
  for (std::size_t k = 0; k < path.size(); ++k)
    s += (k ? "/" : "") + path[k];
  return s;
}

/// "subsection A/B, parameter 'N'" (or "parameter 'N'" at the top level).
std::string parameter_text(const std::vector<std::string> &path, const std::string &name)
{
  return (path.empty() ? std::string() : where_text(path) + ", ") + "parameter '" + name + "'";
}

const char *listing_hint = "softgrains --print-parameters lists every parameter";

/// Reads one file into the handler; `origin` names the place for messages ("case.prm:14").
class Reader
{
public:
  Reader(dealii::ParameterHandler &prm) : prm_(prm), declared_(Declared::of(prm)) {}

  /// `shown`: the name as the include line gives it (for messages).
  void file(const std::string &path, const std::string &included_from, const std::string &shown = "")
  {
    const std::string name = shown.empty() ? path : shown;
    std::error_code             ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    const std::string           key       = ec ? path : canonical.string();
    if (std::find(stack_.begin(), stack_.end(), key) != stack_.end())
      {
        std::string cycle;
        for (auto it = std::find(stack_.begin(), stack_.end(), key); it != stack_.end(); ++it)
          cycle += *it + " -> ";
        throw InputError(included_from + ": include " + quote_value(name) + " makes a cycle (" + cycle + key +
                         "): a file cannot include itself, directly or through others");
      }
    if (stack_.size() >= 32)
      throw InputError(included_from + ": include " + quote_value(name) + ": includes nested deeper than 32 files");
    // Only regular files of a sane size: an include of /dev/zero or of a folder is an error, not
    // an endless read.
    {
      std::error_code fe;
      const auto      status = std::filesystem::status(path, fe);
      const std::string at   = included_from.empty() ? std::string() : included_from + ": ";
      if (!fe && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        throw InputError(at + "parameter file " + quote_value(name) + " is not a regular file");
      if (!fe && std::filesystem::is_regular_file(status) && std::filesystem::file_size(path, fe) > (16u << 20))
        throw InputError(at + "parameter file " + quote_value(name) + " is over 16 MB: not a parameter file");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in)
      throw InputError((included_from.empty() ? std::string() : included_from + ": ") + "cannot read parameter file " +
                       quote_value(path) + (ec ? ": " + ec.message() : std::string()));
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string text = bytes.str();
    stack_.push_back(key);
    const std::vector<std::string> saved = path_;
    lines(path, text);
    if (path_ != saved)
      throw InputError(path + ": end of file inside " + where_text(path_) + ": a subsection is not closed ('end' missing)");
    stack_.pop_back();
  }

  void set(const std::vector<std::string> &path, const std::string &name, const std::string &value,
           const std::string &origin)
  {
    const Declared *d = &subsection(path, origin);
    const auto      e = d->entries.find(name);
    if (e == d->entries.end())
      {
        std::string msg = origin + ": " + where_text(path) + " has no parameter " + quote_value(name);
        const std::string close = closest_name(name, d->entry_names());
        std::vector<std::string> elsewhere;
        declared_.find(name, "", elsewhere);
        if (!close.empty())
          msg += "; did you mean '" + close + "'?";
        else if (!elsewhere.empty())
          {
            // Every subsection that has it (e.g. 'Time step': Time stepping for disks, DEM for spheres).
            auto place = [](const std::string &s) { return s.empty() ? std::string("the top level") : "subsection " + s; };
            msg += "; it is a parameter of " + place(elsewhere.front());
            for (std::size_t k = 1; k < elsewhere.size(); ++k)
              msg += (k + 1 == elsewhere.size() ? " and of " : ", of ") + place(elsewhere[k]);
          }
        else if (d->subsections.count(name))
          msg += "; '" + name + "' is a subsection (subsection " + name + " ... end)";
        throw InputError(msg + " (" + listing_hint + ")");
      }
    check_number_range(path, name, value, e->second, origin);
    for (const std::string &s : path)
      prm_.enter_subsection(s);
    try
      {
        prm_.set(name, value);
      }
    catch (const dealii::ExceptionBase &)
      {
        for (std::size_t k = 0; k < path.size(); ++k)
          prm_.leave_subsection();
        throw InputError(origin + ": " + parameter_text(path, name) + ": " + quote_value(value) +
                         " is not valid; allowed: " + e->second);
      }
    for (std::size_t k = 0; k < path.size(); ++k)
      prm_.leave_subsection();
  }

private:
  [[noreturn]] void unknown_subsection(const Declared &d, const std::vector<std::string> &here, const std::string &name,
                                       const std::string &origin) const
  {
    std::string       msg   = origin + ": " + where_text(here) + " has no subsection " + quote_value(name);
    const std::string close = closest_name(name, d.subsection_names());
    if (!close.empty())
      msg += "; did you mean '" + close + "'?";
    else if (d.entries.count(name))
      msg += "; '" + name + "' is a parameter (set " + name + " = ...)";
    else if (!here.empty() && declared_.subsections.count(name))
      msg += "; '" + name + "' is a top-level subsection: is an 'end' missing before this line?";
    else
      {
        std::string all;
        for (const std::string &s : d.subsection_names())
          all += (all.empty() ? "" : ", ") + s;
        msg += all.empty() ? std::string("; it has none") : "; it has: " + all;
      }
    throw InputError(msg + " (" + listing_hint + ")");
  }

  /// Doubles that over- or underflow: deal.II's Double pattern passes a subnormal (4.9e-324),
  /// which later fails an assertion; a parameter of this program is never meant to be one.
  void check_number_range(const std::vector<std::string> &path, const std::string &name, const std::string &value,
                          const std::string &pattern, const std::string &origin)
  {
    if (pattern.find("Double") == std::string::npos)
      return;
    std::string token;
    auto check = [&] {
      if (token.empty())
        return;
      const char *s   = token.c_str();
      char       *end = nullptr;
      errno           = 0;
      const double x  = std::strtod(s, &end);
      const bool   number = end != s && *end == '\0';
      if (number && (errno == ERANGE || !std::isfinite(x) || (x != 0. && std::abs(x) < DBL_MIN)))
        throw InputError(origin + ": " + parameter_text(path, name) + ": " + quote_value(token) +
                         " is outside the range of normal doubles (magnitude 2.2e-308 to 1.8e308, or 0); allowed: " +
                         pattern);
      token.clear();
    };
    for (char c : value)
      if (c == ',' || c == ' ' || c == '\t')
        check();
      else
        token += c;
    check();
  }

  void lines(const std::string &file, const std::string &text)
  {
    // Control bytes other than tab and line ends mean a binary or corrupt file; a NUL would also
    // cut every later message short.
    {
      unsigned line = 1;
      for (std::size_t i = 0; i < text.size();)
        {
          const unsigned char c = text[i];
          const std::size_t   n = utf8_length(text, i);
          if (c == '\n')
            ++line;
          if (n == 0 || (c < 0x20 && c != '\t' && c != '\r' && c != '\n') || c == 0x7f)
            {
              char b[8];
              std::snprintf(b, sizeof b, "\\x%02x", unsigned(c));
              throw InputError(file + ":" + std::to_string(line) + ": byte " + b +
                               " is not text (a parameter file is UTF-8 text: printable characters, tabs and line ends)");
            }
          i += n;
        }
    }
    std::istringstream in(text);
    unsigned           n = 0;
    for (std::string raw; std::getline(in, raw);)
      {
        ++n;
        const unsigned first = n;
        std::string    line  = strip_comment(raw);
        // A line ending in '\' continues on the next (deal.II's rule).
        while (!trim(line).empty() && trim(line).back() == '\\' && std::getline(in, raw))
          {
            ++n;
            std::string t = trim(line);
            t.pop_back();
            line = t + " " + trim(strip_comment(raw));
          }
        line = trim(line);
        if (line.empty())
          continue;
        const std::string origin = file + ":" + std::to_string(first);
        const std::string word   = lower(line.substr(0, line.find_first_of(" \t")));
        const std::string rest   = trim(line.substr(word.size()));
        if (word == "subsection")
          {
            if (rest.empty())
              throw InputError(origin + ": 'subsection' without a name");
            std::vector<std::string> p = path_;
            p.push_back(rest);
            subsection(p, origin);
            path_.push_back(rest);
          }
        else if (word == "end")
          {
            if (path_.empty())
              throw InputError(origin + ": 'end' without an open subsection");
            path_.pop_back();
          }
        else if (word == "set")
          {
            const auto eq = rest.find('=');
            if (eq == std::string::npos || trim(rest.substr(0, eq)).empty())
              throw InputError(origin + ": expected 'set Name = value', got " + quote_value(line));
            set(path_, trim(rest.substr(0, eq)), trim(rest.substr(eq + 1)), origin);
          }
        else if (word == "include")
          {
            if (rest.empty())
              throw InputError(origin + ": 'include' without a file name");
            std::filesystem::path inc(rest);
            std::error_code       ec;
            if (inc.is_relative())
              {
                const std::filesystem::path beside = std::filesystem::path(file).parent_path() / inc;
                if (std::filesystem::exists(beside, ec))
                  inc = beside;
              }
            if (!std::filesystem::exists(inc, ec))
              throw InputError(origin + ": include " + quote_value(rest) + ": no such file" +
                               (ec ? " (" + ec.message() + ")" : std::string()) +
                               " (relative names: to the including file's folder, then the working directory)");
            this->file(inc.string(), origin, rest);
          }
        else
          throw InputError(origin + ": " + quote_value(line) +
                           " is not a parameter line (expected 'subsection Name', 'end', 'set Name = value', 'include "
                           "file' or a '#' comment)");
      }
  }

  /// The declarations of the subsection at `path`; an unknown name on the way is an error.
  const Declared &subsection(const std::vector<std::string> &path, const std::string &origin) const
  {
    const Declared *d = &declared_;
    for (std::size_t k = 0; k < path.size(); ++k)
      {
        const auto it = d->subsections.find(path[k]);
        if (it == d->subsections.end())
          unknown_subsection(*d, std::vector<std::string>(path.begin(), path.begin() + k), path[k], origin);
        d = &it->second;
      }
    return *d;
  }

  static std::string strip_comment(const std::string &line)
  {
    // '#' starts a comment, '\#' is a literal '#'.
    std::string out;
    for (std::size_t i = 0; i < line.size(); ++i)
      if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '#')
        out += '#', ++i;
      else if (line[i] == '#')
        break;
      else
        out += line[i];
    return out;
  }

  dealii::ParameterHandler &prm_;
  Declared                  declared_;
  std::vector<std::string>  stack_; ///< files being read (include chain)
  std::vector<std::string>  path_;  ///< current subsection path
};
} // namespace

std::string quote_value(const std::string &value)
{
  std::string s;
  std::size_t shown = 0;
  for (std::size_t i = 0; i < value.size() && shown < 60; ++shown)
    {
      const unsigned char c = value[i];
      const std::size_t   n = utf8_length(value, i);
      if (n == 0 || c < 0x20 || c == 0x7f)
        {
          char b[8];
          std::snprintf(b, sizeof b, "\\x%02x", unsigned(c));
          s += b;
          ++i;
        }
      else
        s += value.substr(i, n), i += n;
    }
  s = "'" + s + "'";
  if (value.size() > 60)
    s += "... (" + std::to_string(value.size()) + " characters)";
  return s;
}

std::string closest_name(const std::string &name, const std::vector<std::string> &candidates)
{
  const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
  std::string       best;
  std::size_t       best_d = limit + 1;
  for (const std::string &c : candidates)
    {
      const std::size_t d = edit_distance(lower(name), lower(c));
      if (d < best_d)
        best_d = d, best = c;
    }
  return best;
}

void read_prm_file(dealii::ParameterHandler &prm, const std::string &file, const std::vector<std::string> &overrides)
{
  Reader r(prm); // one listing of the declarations for the file and every override
  r.file(file, "");
  for (const std::string &o : overrides)
    {
      const std::string origin = "--set " + quote_value(o);
      const auto        eq     = o.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError(origin + ": expected Subsection/Name=value");
      std::vector<std::string> path;
      std::string              part;
      for (char c : o.substr(0, eq))
        if (c == '/')
          path.push_back(trim(part)), part.clear();
        else
          part += c;
      r.set(path, trim(part), trim(o.substr(eq + 1)), origin);
    }
}
} // namespace softgrains
