#include <softgrains/io/parameter_helpers.h>
#include <softgrains/scene/scene_walls.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <set>
#include <sstream>

namespace softgrains
{
namespace
{
std::string trim(const std::string &x)
{
  const auto a = x.find_first_not_of(" \t"), b = x.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : x.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string &s, char sep)
{
  std::vector<std::string> out;
  std::string              item;
  std::istringstream       in(s);
  while (std::getline(in, item, sep))
    out.push_back(trim(item));
  if (!s.empty() && s.back() == sep)
    out.emplace_back();
  return out;
}

const char *syntax = "each wall is 'name: point x y, normal nx ny' (a line) or 'name: from x0 y0 to x1 y1' (a "
                     "segment) followed by at most one of 'fixed' (the default), 'velocity v' [m/s along the normal], "
                     "'force F' [N/m along the normal], 'pressure P length L' [Pa, m: force P L; a segment's own length "
                     "if L is left out], and optionally 'mass m' [kg/m, required with force or pressure] and "
                     "'friction mu' [-, default: Materials/Wall friction]; walls separated by ';'";

/// The numbers after the keyword of an item, exactly n of them, finite.
std::vector<double> numbers(const std::string &wall, const std::string &item, std::istringstream &in, unsigned n)
{
  std::vector<double> v;
  double              x;
  while (in >> x)
    v.push_back(x);
  in.clear();
  std::string rest;
  if (v.size() != n || (in >> rest))
    throw InputError("wall '" + wall + "': '" + item + "' needs " + std::to_string(n) + " number" + (n > 1 ? "s" : ""));
  for (double y : v)
    if (!std::isfinite(y))
      throw InputError("wall '" + wall + "': '" + item + "': numbers must be finite");
  return v;
}
} // namespace

std::vector<WallSpec> SceneWalls::parse_list(const std::string &text)
{
  std::vector<WallSpec> walls;
  std::set<std::string> names;
  for (const std::string &entry : split(text, ';'))
    {
      if (entry.empty())
        throw InputError("an empty wall (two ';' in a row, or one at the end); " + std::string(syntax));
      const auto colon = entry.find(':');
      if (colon == std::string::npos || trim(entry.substr(0, colon)).empty())
        throw InputError("'" + entry.substr(0, 60) + "' has no name: " + syntax);
      WallSpec          w;
      const std::string name = trim(entry.substr(0, colon));
      if (!names.insert(name).second)
        throw InputError("two walls are named '" + name + "'");
      w.wall.name = name;
      bool   has_point = false, has_normal = false, has_mode = false, has_mass = false, has_from = false;
      double pressure = NAN, length = NAN; // 'pressure P [length L]': the force once the wall's length is known
      for (const std::string &item : split(entry.substr(colon + 1), ','))
        {
          std::istringstream in(item);
          std::string        key;
          in >> key;
          auto once = [&](bool &seen) {
            if (seen)
              throw InputError("wall '" + name + "': '" + key + "' given twice");
            seen = true;
          };
          if (key == "point")
            {
              once(has_point);
              const auto v = numbers(name, item, in, 2);
              w.point      = Vec2(v[0], v[1]);
            }
          else if (key == "from")
            {
              once(has_from);
              double      x0, y0, x1, y1;
              std::string word;
              if (!(in >> x0 >> y0) || !(in >> word) || word != "to" || !(in >> x1 >> y1) || (in >> word) ||
                  !std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
                throw InputError("wall '" + name + "': '" + item + "' is not 'from x0 y0 to x1 y1' with finite numbers [m]");
              const Vec2 a(x0, y0), b(x1, y1), d = b - a;
              if (!(d.norm() > 0.))
                throw InputError("wall '" + name + "': a segment's two ends must differ");
              // The segment's normal: its direction turned a quarter turn anticlockwise (a floor
              // 'from 0 0 to 1 0' has the normal 0 1); velocity and force act along it.
              w.point            = 0.5 * (a + b);
              w.wall.normal      = Vec2(-d.y(), d.x()).normalized();
              w.wall.half_length = 0.5 * d.norm();
            }
          else if (key == "normal")
            {
              once(has_normal);
              const auto v = numbers(name, item, in, 2);
              const Vec2 n(v[0], v[1]);
              if (!(n.norm() > 0.))
                throw InputError("wall '" + name + "': the normal must not be zero");
              w.wall.normal = n.normalized();
            }
          else if (key == "fixed")
            {
              once(has_mode);
              numbers(name, item, in, 0);
              w.wall.mode = WallMode::fixed;
            }
          else if (key == "velocity")
            {
              once(has_mode);
              w.wall.mode  = WallMode::velocity;
              w.wall.speed = numbers(name, item, in, 1)[0];
            }
          else if (key == "force")
            {
              once(has_mode);
              w.wall.mode  = WallMode::force;
              w.wall.force = numbers(name, item, in, 1)[0];
            }
          else if (key == "pressure")
            {
              once(has_mode);
              std::string word;
              bool        ok = bool(in >> pressure) && std::isfinite(pressure);
              if (ok && (in >> word))
                ok = word == "length" && (in >> length) && length > 0. && std::isfinite(length) && !(in >> word);
              if (!ok)
                throw InputError("wall '" + name + "': '" + item + "' is not 'pressure P length L' with L > 0 [Pa, m] "
                                 "(or 'pressure P' on a segment)");
              w.wall.mode = WallMode::force;
            }
          else if (key == "mass")
            {
              once(has_mass);
              w.wall.mass = numbers(name, item, in, 1)[0];
              if (!(w.wall.mass > 0.))
                throw InputError("wall '" + name + "': the mass must be > 0 [kg/m]");
            }
          else if (key == "friction")
            {
              w.wall.friction = numbers(name, item, in, 1)[0];
              if (!(w.wall.friction >= 0.))
                throw InputError("wall '" + name + "': the friction coefficient must be >= 0");
            }
          else
            throw InputError("wall '" + name + "': '" + item.substr(0, 60) + "' is not understood; " + syntax);
        }
      if (has_from && (has_point || has_normal))
        throw InputError("wall '" + name + "': a segment is given by 'from x0 y0 to x1 y1' alone, a line by 'point x y' "
                         "and 'normal nx ny': not both");
      if (!has_from && (!has_point || !has_normal))
        throw InputError("wall '" + name + "' needs 'point x y' and 'normal nx ny' (a line) or 'from x0 y0 to x1 y1' (a "
                         "segment)");
      if (!std::isnan(pressure))
        {
          if (std::isnan(length) && !has_from)
            throw InputError("wall '" + name + "': 'pressure P' needs 'length L' on a line (a segment's is its own)");
          w.wall.force = pressure * (std::isnan(length) ? 2. * w.wall.half_length : length);
        }
      if (w.wall.mode == WallMode::force && !has_mass)
        throw InputError("wall '" + name + "' is force or pressure driven: it needs 'mass m' [kg/m]");
      if (w.wall.mode != WallMode::force && has_mass)
        throw InputError("wall '" + name + "': 'mass' applies to force or pressure driven walls only (the others are "
                         "moved kinematically)");
      walls.push_back(w);
    }
  return walls;
}

void SceneWalls::declare_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Scene");
  prm.declare_entry("Walls", "box", dealii::Patterns::Anything(),
                    "box: the four walls of the sample's box [0, W] x [0, H] (bottom, right, top, left), driven as "
                    "the protocol drives them (compaction: pressure; calibration: strain; dynamics: fixed). none: "
                    "no walls. Otherwise a list of walls separated by ';'. A line is 'name: point x y, normal nx ny' "
                    "(a point of the line [m] and the normal pointing into the domain, any orientation; one-sided: "
                    "grains stay on the side its normal points to). A segment is 'name: from x0 y0 to x1 y1' "
                    "(two-sided: grains touch either face or an end; its normal is the direction from the first end "
                    "to the second turned a quarter turn anticlockwise; rigid grains only). Each is followed by at "
                    "most one of 'fixed' (default), 'velocity v' (moves along its normal at v [m/s]), 'force F' (a "
                    "mass pushed along its normal by F [N/m]), 'pressure P length L' (force P L; a segment's own "
                    "length if L is left out), then 'mass m' [kg/m] for force or pressure walls and optionally "
                    "'friction mu' (default: Materials/Wall friction). Walls only translate along their normal. "
                    "Example: 'floor: point 0 0, normal 0 1, friction 0.5; piston: point 0 0.02, normal 0 -1, "
                    "pressure 1e4 length 0.02, mass 0.1; ledge: from 0.01 0.01 to 0.02 0.01'.");
  prm.leave_subsection();
}

SceneWalls SceneWalls::parse_parameters(dealii::ParameterHandler &prm, const std::string &file)
{
  prm.enter_subsection("Scene");
  const std::string text = trim(prm.get("Walls"));
  prm.leave_subsection();
  SceneWalls s;
  if (text == "box")
    s.kind = Kind::box;
  else if (text == "none")
    s.kind = Kind::none;
  else
    {
      s.kind = Kind::list;
      try
        {
          s.list = parse_list(text);
        }
      catch (const InputError &e)
        {
          invalid(file, "subsection Scene, parameter 'Walls'", e.what());
        }
    }
  return s;
}
} // namespace softgrains
