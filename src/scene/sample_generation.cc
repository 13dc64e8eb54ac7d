#include <softgrains/scene/sample_generation.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

namespace softgrains
{
std::vector<double> sample_radii(const SampleSpec &spec)
{
  std::mt19937_64     rng(spec.seed);
  std::vector<double> r(spec.n_grains);
  if (spec.distribution == SizeDistribution::uniform)
    {
      std::uniform_real_distribution<double> U(1. - spec.dispersion, 1. + spec.dispersion);
      for (double &x : r)
        x = 0.5 * spec.mean_diameter * U(rng);
    }
  else
    {
      // Equal numbers of small and large disks with mean diameter d_mean.
      const double d_small = 2. * spec.mean_diameter / (1. + spec.diameter_ratio);
      for (unsigned i = 0; i < spec.n_grains; ++i)
        r[i] = 0.5 * d_small * (i % 2 ? spec.diameter_ratio : 1.);
      std::shuffle(r.begin(), r.end(), rng);
    }
  return r;
}

namespace
{
/// The placed disks (inflated radii) on a grid of columns and rows that grows upwards.
class DepositionGrid
{
public:
  DepositionGrid(double width, double cell) : cell_(cell), nx_(std::max(1, int(width / cell) + 1)) {}

  void add(unsigned i, const Vec2 &x)
  {
    const int cy = std::max(0, int(x.y() / cell_));
    if (int(rows_.size()) <= cy)
      rows_.resize(cy + 1, std::vector<std::vector<unsigned>>(nx_));
    rows_[cy][column(x.x())].push_back(i);
  }
  /// Calls f(j) for every disk in the columns overlapping [x0, x1] and rows [y0, y1].
  template <class F>
  void visit(double x0, double x1, double y0, double y1, F &&f) const
  {
    const int c0 = column(x0), c1 = column(x1);
    const int r0 = std::max(0, int(std::floor(y0 / cell_)));
    const int r1 = std::min(int(rows_.size()) - 1, int(std::floor(y1 / cell_)));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c)
        for (unsigned j : rows_[r][c])
          f(j);
  }
  double top() const { return rows_.size() * cell_; }

private:
  int column(double x) const { return std::clamp(int(x / cell_), 0, nx_ - 1); }

  double                                       cell_;
  int                                          nx_;
  std::vector<std::vector<std::vector<unsigned>>> rows_;
};

struct Support
{
  enum Kind { none, disk, wall_left, wall_right, floor } kind = none;
  unsigned j = 0;
};
} // namespace

DiskSample deposit(const SampleSpec &spec)
{
  const std::vector<double> radius = sample_radii(spec);
  const double              gapf   = 1. + spec.deposition_gap;
  double area = 0., r_max = 0.;
  for (double r : radius)
    {
      area += M_PI * r * r;
      r_max = std::max(r_max, r * gapf);
    }
  const double W = std::sqrt(area / (0.8 * spec.aspect_ratio));
  if (W < 2. * r_max * 1.01)
    throw InputError("Sample: the box would be narrower than the largest grain; use more grains or a smaller 'Aspect ratio'");

  std::mt19937_64                        rng(spec.seed + 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> U(0., 1.);
  DepositionGrid                         grid(W, 2. * r_max);
  std::vector<Vec2>                      x(radius.size());
  std::vector<double>                    rho(radius.size());
  const double                           eps = 1e-12 * spec.mean_diameter;

  for (unsigned i = 0; i < radius.size(); ++i)
    {
      const double R = radius[i] * gapf;
      rho[i]         = R;
      Vec2 p(R + (W - 2. * R) * U(rng), grid.top() + 2. * r_max + R);

      // Falls vertically from p: the highest contact below among disks and the floor.
      auto fall = [&](Vec2 &p, Support &s) {
        double best = R;
        s.kind      = Support::floor;
        grid.visit(p.x() - R - 2. * r_max, p.x() + R + 2. * r_max, 0., p.y() + eps, [&](unsigned j) {
          const double dx = p.x() - x[j].x(), D = R + rho[j];
          if (std::abs(dx) >= D)
            return;
          const double y = x[j].y() + std::sqrt(D * D - dx * dx);
          if (y > best && y <= p.y() + eps)
            best = y, s.kind = Support::disk, s.j = j;
        });
        p.y() = best;
      };

      Support s;
      fall(p, s);
      for (int iter = 0; iter < 10000 && s.kind == Support::disk; ++iter)
        {
          // Roll over support j, downhill, until a second support stops it.
          const unsigned j   = s.j;
          const Vec2     c   = x[j];
          const double   D   = R + rho[j];
          const double   phi0 = std::atan2(p.y() - c.y(), p.x() - c.x());
          const double   dir = (p.x() >= c.x()) ? -1. : 1.; // angle decreases on the right side
          const double   phi_end = dir < 0. ? 0. : M_PI;    // horizontal: leaves the support
          // First obstacle along the arc: the travelled angle |phi - phi0| is minimised.
          double  best = std::abs(phi_end - phi0);
          Support hit;
          // A candidate counts only where the arc enters the obstacle's forbidden region:
          // `outward` is the obstacle's outward normal at the meeting point, and the arc moves
          // along dir * dp/dphi = dir * D (-sin phi, cos phi).
          auto enters = [&](double phi, const Vec2 &outward) {
            return dir * (-std::sin(phi) * outward.x() + std::cos(phi) * outward.y()) < 0.;
          };
          auto consider = [&](double phi, Support cand) {
            // Travelled angle on the arc actually rolled over (phi0 to phi_end, within [0, pi]);
            // candidates behind the disk or beyond the end have travel outside (0, best).
            const double travel = dir * (phi - phi0);
            if (travel > -1e-12 && travel < best)
              best = travel, hit = cand;
          };
          grid.visit(c.x() - D - R - 2. * r_max, c.x() + D + R + 2. * r_max, c.y() - D - R - 2. * r_max,
                     c.y() + D + R + 2. * r_max, [&](unsigned k) {
                       if (k == j)
                         return;
                       const Vec2   e = x[k] - c;
                       const double d = e.norm(), Dk = R + rho[k];
                       if (d >= D + Dk || d <= std::abs(D - Dk))
                         return;
                       // Circle |p - c| = D meets |p - x_k| = Dk at angles base +- delta.
                       const double base  = std::atan2(e.y(), e.x());
                       const double cosd  = (D * D + d * d - Dk * Dk) / (2. * D * d);
                       const double delta = std::acos(std::clamp(cosd, -1., 1.));
                       for (double phi : {base + delta, base - delta})
                         {
                           const Vec2 q = c + D * Vec2(std::cos(phi), std::sin(phi));
                           if (enters(phi, q - x[k]))
                             consider(std::remainder(phi, 2. * M_PI), Support{Support::disk, k});
                         }
                     });
          // Walls x = R, x = W - R and the floor y = R, as lines met by the arc.
          auto line_x = [&](double X, double inward, Support::Kind kind) {
            const double cs = (X - c.x()) / D;
            if (std::abs(cs) <= 1.)
              for (double phi : {std::acos(cs), -std::acos(cs)})
                if (enters(phi, Vec2(inward, 0.)))
                  consider(phi, Support{kind, 0});
          };
          line_x(R, 1., Support::wall_left);
          line_x(W - R, -1., Support::wall_right);
          {
            const double sn = (R - c.y()) / D;
            if (std::abs(sn) <= 1.)
              for (double phi : {std::asin(sn), M_PI - std::asin(sn)})
                if (enters(phi, Vec2(0., 1.)))
                  consider(std::remainder(phi, 2. * M_PI), Support{Support::floor, 0});
          }
          const double phi = phi0 + dir * best;
          p                = c + D * Vec2(std::cos(phi), std::sin(phi));
          if (hit.kind == Support::none)
            {
              // Rolled off the side of j: falls again from there.
              p.x()    = std::clamp(c.x() + (dir < 0. ? D : -D), R, W - R);
              p.y() -= eps;
              fall(p, s);
              continue;
            }
          if (hit.kind != Support::disk)
            {
              s = hit; // a wall or the floor cradles it together with j
              break;
            }
          const double xk = x[hit.j].x();
          if ((p.x() - c.x()) * (p.x() - xk) <= 0.)
            {
              s = hit; // between its two supports: stable
              break;
            }
          s = hit; // both supports on one side: roll on over the new one
        }
      x[i] = p;
      grid.add(i, p);
    }

  DiskSample out;
  out.radii   = radius;
  out.centres = x;
  out.width   = W;
  double top  = 0.;
  for (unsigned i = 0; i < x.size(); ++i)
    top = std::max(top, x[i].y() + rho[i]);
  out.height = top;
  return out;
}

DiskSample read_sample(const std::string &file, double width, double height)
{
  std::ifstream in(file);
  if (!in)
    throw InputError("cannot open positions file '" + file + "' (subsection Sample, parameter 'Positions file')");
  DiskSample  s;
  s.width  = width;
  s.height = height;
  std::string line;
  for (unsigned ln = 1; std::getline(in, line); ++ln)
    {
      const auto hash = line.find('#');
      if (hash != std::string::npos)
        line.erase(hash);
      std::istringstream  is(line);
      std::vector<double> col;
      std::string         word;
      while (is >> word)
        {
          char  *end = nullptr;
          const double value = std::strtod(word.c_str(), &end);
          if (end == word.c_str() || *end != '\0' || !std::isfinite(value))
            throw InputError(file + ":" + std::to_string(ln) + ": '" + word.substr(0, 40) + "' is not a finite number");
          col.push_back(value);
        }
      if (col.empty())
        continue;
      const std::string where = file + ":" + std::to_string(ln) + ": ";
      if (col.size() != 3 && col.size() != 6 && col.size() != 7)
        throw InputError(where + "expected 'x y radius' [m], optionally followed by 'vx vy omega' [m/s, rad/s] and "
                         "'material', got " + std::to_string(col.size()) + " numbers");
      const double x = col[0], y = col[1], r = col[2];
      if (!(r > 0.))
        throw InputError(where + "radius must be > 0, got " + std::to_string(r));
      if (col.size() >= 6)
        {
          s.velocities.resize(s.radii.size(), Vec3::Zero());
          s.velocities.emplace_back(col[3], col[4], col[5]);
        }
      else if (!s.velocities.empty())
        s.velocities.push_back(Vec3::Zero());
      const bool has_material = col.size() == 7;
      if (!s.radii.empty() && has_material != !s.materials.empty())
        throw InputError(where + "either every line gives a material (7 numbers) or none does");
      if (has_material)
        {
          if (!(col[6] >= 0.) || col[6] != std::floor(col[6]) || col[6] > 1e6)
            throw InputError(where + "the material must be an index 0, 1, ..., got " + std::to_string(col[6]));
          s.materials.push_back(unsigned(col[6]));
        }
      if (width > 0. && height > 0. && (x - r < 0. || x + r > width || y - r < 0. || y + r > height))
        throw InputError(file + ":" + std::to_string(ln) + ": disk overlaps a wall of the box [0, " +
                         std::to_string(width) + "] x [0, " + std::to_string(height) + "]");
      s.centres.emplace_back(x, y);
      s.radii.push_back(r);
    }
  if (!s.velocities.empty())
    s.velocities.resize(s.radii.size(), Vec3::Zero());
  if (s.radii.empty())
    throw InputError("positions file '" + file + "' holds no disk");
  // Overlap check on a sort by x (files are small enough; this runs once).
  std::vector<unsigned> order(s.radii.size());
  for (unsigned i = 0; i < order.size(); ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(), [&](unsigned a, unsigned b) { return s.centres[a].x() < s.centres[b].x(); });
  double rmax = *std::max_element(s.radii.begin(), s.radii.end());
  for (unsigned a = 0; a < order.size(); ++a)
    for (unsigned b = a + 1; b < order.size(); ++b)
      {
        const unsigned i = order[a], j = order[b];
        if (s.centres[j].x() - s.centres[i].x() > 2. * rmax)
          break;
        if ((s.centres[i] - s.centres[j]).norm() < (s.radii[i] + s.radii[j]) * (1. - 1e-9))
          throw InputError(file + ": disks " + std::to_string(i + 1) + " and " + std::to_string(j + 1) +
                           " (data lines) overlap");
      }
  return s;
}
} // namespace softgrains
