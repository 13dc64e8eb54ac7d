#include <softgrains/dem/clump.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softgrains
{
ClumpShape clump_shape(const std::vector<SphereSpec> &spheres, unsigned resolution)
{
  if (spheres.empty() || resolution < 8)
    throw std::invalid_argument("clump_shape: needs spheres and a resolution >= 8");
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const SphereSpec &s : spheres)
    {
      lo = lo.cwiseMin(s.offset - Vec3::Constant(s.radius));
      hi = hi.cwiseMax(s.offset + Vec3::Constant(s.radius));
    }
  const double h  = (hi - lo).maxCoeff() / resolution;
  int          n[3];
  for (int k = 0; k < 3; ++k)
    n[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo[k]) / h)));
  // Moments of the indicator of the union: volume, first and second moments about lo.
  double vol = 0.;
  Vec3   m1  = Vec3::Zero();
  Mat3   m2  = Mat3::Zero();
  const double dv = h * h * h;
  for (int c = 0; c < n[2]; ++c)
    for (int b = 0; b < n[1]; ++b)
      {
        const double y = lo[1] + (b + 0.5) * h, z = lo[2] + (c + 0.5) * h;
        // The x interval each sphere covers on this line; the cells whose centres lie in their union.
        for (int a = 0; a < n[0]; ++a)
          {
            const Vec3 x(lo[0] + (a + 0.5) * h, y, z);
            bool       in = false;
            for (const SphereSpec &s : spheres)
              if ((x - s.offset).squaredNorm() <= s.radius * s.radius)
                {
                  in = true;
                  break;
                }
            if (!in)
              continue;
            vol += dv;
            m1 += dv * x;
            m2.noalias() += dv * x * x.transpose();
          }
      }
  ClumpShape out;
  out.volume = vol;
  out.centre = m1 / vol;
  // Second moment about the centre, then I = tr(S) 1 - S per unit density.
  const Mat3 S = m2 - vol * out.centre * out.centre.transpose();
  const Mat3 I = S.trace() * Mat3::Identity() - S;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(I);
  out.inertia = eig.eigenvalues();
  out.axes    = eig.eigenvectors();
  if (out.axes.determinant() < 0.)
    out.axes.col(2) *= -1.;
  for (const SphereSpec &s : spheres)
    {
      SphereSpec t;
      t.offset = out.axes.transpose() * (s.offset - out.centre);
      t.radius = s.radius;
      out.bounding_radius = std::max(out.bounding_radius, t.offset.norm() + t.radius);
      out.spheres.push_back(t);
    }
  return out;
}

std::vector<SphereSpec> bumpy_sphere(double R, unsigned bumps, double roughness)
{
  if (!(R > 0.) || !(roughness > 0.))
    throw std::invalid_argument("bumpy_sphere: R and the roughness must be > 0");
  std::vector<SphereSpec> s{SphereSpec{Vec3::Zero(), R}};
  const double            golden = M_PI * (3. - std::sqrt(5.));
  for (unsigned k = 0; k < bumps; ++k)
    {
      const double z = bumps == 1 ? 1. : 1. - 2. * (k + 0.5) / bumps, r = std::sqrt(std::max(0., 1. - z * z));
      const double phi = golden * k;
      s.push_back(SphereSpec{R * Vec3(r * std::cos(phi), r * std::sin(phi), z), roughness * R});
    }
  return s;
}

unsigned add_clump(Particles &p, const ClumpShape &shape, double rho, const Vec3 &x, const Quat &q, unsigned material)
{
  return p.add_clump(x, q, shape.spheres, rho * shape.volume, rho * shape.inertia, shape.volume, material);
}
} // namespace softgrains
