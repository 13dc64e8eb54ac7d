#include <softgrains/dem/contact_loop.h>
#include <softgrains/dem/dem_stepper.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace softgrains
{
DemStepper::DemStepper(Particles &particles, Domain &domain, Walls &walls, const ContactLaws &laws, const DemSettings &s)
  : p_(particles), d_(domain), w_(walls), laws_(&laws), s_(s)
{
  if (!(s_.dt > 0.) || !(s_.skin > 0.))
    throw std::invalid_argument("DemStepper: the time step and the skin must be > 0");
  force_.assign(p_.n_bodies(), Vec3::Zero());
  torque_.assign(p_.n_bodies(), Vec3::Zero());
  wall_xi_.assign(w_.size(), std::vector<Vec3>(p_.n_spheres(), Vec3::Zero()));
  w_.force.assign(w_.size(), Vec3::Zero());
  if (!p_.all_single_spheres())
    {
      L_world_.resize(p_.n_bodies());
      for (unsigned b = 0; b < p_.n_bodies(); ++b)
        L_world_[b] = p_.world_inertia(b) * p_.omega[b];
    }
  rebuild();
  compute_forces(false);
}

double DemStepper::time_step(const Particles &p, const ContactLaws &laws, double steps_per_contact, bool walls)
{
  const unsigned      n = laws.n_materials;
  std::vector<double> mmin(n, 1e300), rmin(n, 1e300);
  for (unsigned s = 0; s < p.n_spheres(); ++s)
    {
      const unsigned a = p.material[s];
      mmin[a]          = std::min(mmin[a], p.mass[p.body[s]]);
      rmin[a]          = std::min(rmin[a], p.radius[s]);
    }
  double tc = 1e300;
  for (unsigned a = 0; a < n; ++a)
    {
      if (mmin[a] == 1e300)
        continue;
      for (unsigned b = 0; b < n; ++b)
        if (mmin[b] < 1e300)
          tc = std::min(tc, laws.of(a, b).contact_time(laws.pair(a, b), mmin[a] * mmin[b] / (mmin[a] + mmin[b]),
                                                       rmin[a] * rmin[b] / (rmin[a] + rmin[b])));
      if (walls)
        tc = std::min(tc, laws.of(a, n).contact_time(laws.wall_pair(a), mmin[a], rmin[a]));
    }
  return tc / steps_per_contact;
}

void DemStepper::rebuild()
{
  // Bodies back into the box: the pairs' images are fixed at the build, and bounded coordinates
  // keep their precision.
  for (unsigned b = 0; b < p_.n_bodies(); ++b)
    p_.x[b] = d_.wrap(p_.x[b]);
  p_.update_sphere_positions();
  list_.build(p_, d_, s_.skin, laws_->of_pair, laws_->n_materials, static_cast<unsigned>(laws_->laws.size()));
  check_contacts();
}

void DemStepper::step(bool want_virial)
{
  const double h = s_.dt;
  kick(0.5 * h);
  // Drift, with the box's affine strain and the walls' motion.
  for (unsigned b = 0; b < p_.n_bodies(); ++b)
    p_.x[b] += h * p_.v[b];
  if (!p_.all_single_spheres())
    for (unsigned b = 0; b < p_.n_bodies(); ++b)
      {
        const double w = p_.omega[b].norm();
        if (w > 0.)
          p_.q[b] = (Quat(Eigen::AngleAxisd(w * h, p_.omega[b] / w)) * p_.q[b]).normalized();
        p_.omega[b] = p_.world_inertia(b).ldlt().solve(L_world_[b]);
      }
  if (d_.deforming())
    {
      Vec3 scale = Vec3::Ones();
      for (int k = 0; k < 3; ++k)
        if (d_.periodic[k])
          scale[k] = std::exp(d_.rate[k] * h);
      for (unsigned b = 0; b < p_.n_bodies(); ++b)
        p_.x[b] = d_.lo + (p_.x[b] - d_.lo).cwiseProduct(scale);
      d_.L = d_.L.cwiseProduct(scale);
    }
  for (PlaneWall &w : w_.planes)
    w.point += h * w.velocity;
  time_ += h;
  ++steps_;
  p_.update_sphere_positions();
  if (list_.needs_rebuild(p_, d_))
    rebuild();
  else if (steps_ % 1000 == 0) // a static packing rebuilds rarely: its contacts are checked anyway
    check_contacts();
  compute_forces(want_virial);
  kick(0.5 * h);
}

void DemStepper::kick(double h)
{
  const unsigned nb = p_.n_bodies();
  for (unsigned b = 0; b < nb; ++b)
    p_.v[b] += (h * p_.inv_mass[b]) * force_[b];
  if (p_.all_single_spheres())
    for (unsigned b = 0; b < nb; ++b)
      p_.omega[b] += (h / p_.inertia[b][0]) * torque_[b];
  else
    for (unsigned b = 0; b < nb; ++b)
      {
        L_world_[b] += h * torque_[b];
        p_.omega[b] = p_.world_inertia(b).ldlt().solve(L_world_[b]);
      }
}

void DemStepper::compute_forces(bool want_virial)
{
  const unsigned nb = p_.n_bodies();
  if (s_.gravity.squaredNorm() > 0.)
    for (unsigned b = 0; b < nb; ++b)
      force_[b] = p_.mass[b] * s_.gravity;
  else
    std::fill(force_.begin(), force_.end(), Vec3::Zero());
  std::fill(torque_.begin(), torque_.end(), Vec3::Zero());
  if (s_.translational_damping > 0.)
    for (unsigned b = 0; b < nb; ++b)
      force_[b] -= s_.translational_damping * p_.v[b];
  if (s_.rotational_damping > 0.)
    for (unsigned b = 0; b < nb; ++b)
      {
        const double r = p_.radius[p_.first_sphere[b]];
        torque_[b] -= s_.rotational_damping * r * r * p_.omega[b];
      }
  virial_.setZero();
  PairForceTarget t;
  t.particles = &p_;
  t.domain    = &d_;
  t.dt        = s_.dt;
  t.force     = &force_;
  t.torque    = &torque_;
  t.virial    = want_virial ? &virial_ : nullptr;
  for (std::size_t k = 0; k < laws_->laws.size(); ++k)
    laws_->laws[k]->add_pair_forces(list_.by_law[k], t);
  if (!w_.empty())
    wall_forces();
}

void DemStepper::wall_forces()
{
  const unsigned nw = w_.size(), np = static_cast<unsigned>(w_.planes.size());
  ContactPoint   c;
  c.dt          = s_.dt;
  wall_w2max_   = 0.;
  wall_overlap_ = 0.;
  for (unsigned w = 0; w < nw; ++w)
    {
      Vec3 total = Vec3::Zero();
      std::vector<Vec3> &xi = wall_xi_[w];
      for (unsigned s = 0; s < p_.n_spheres(); ++s)
        {
          const Vec3  &x = p_.sphere_x[s];
          const double R = p_.radius[s];
          Vec3         wall_v = Vec3::Zero();
          if (w < np)
            {
              const PlaneWall &pl   = w_.planes[w];
              const double     dist = (x - pl.point).dot(pl.normal);
              if (dist >= R)
                {
                  xi[s].setZero();
                  continue;
                }
              c.delta = R - dist;
              c.n     = -pl.normal;
              c.R_eff = R;
              wall_v  = pl.velocity;
            }
          else
            {
              const CylinderWall &cy  = w_.cylinders[w - np];
              Vec3                rp  = x - cy.point;
              rp -= rp.dot(cy.axis) * cy.axis;
              const double rho = rp.norm();
              if (rho + R <= cy.radius || rho == 0.)
                {
                  xi[s].setZero();
                  continue;
                }
              c.delta = rho + R - cy.radius;
              c.n     = rp / rho;
              c.R_eff = R * cy.radius / (cy.radius - R); // concave: 1/R* = 1/R - 1/R_c
            }
          const unsigned b   = p_.body[s];
          const Vec3     br  = (x - p_.x[b]) + (R - 0.5 * c.delta) * c.n;
          const Vec3     vrel = wall_v - p_.v[b] - p_.omega[b].cross(br);
          c.vn              = vrel.dot(c.n);
          c.vt              = vrel - c.vn * c.n;
          c.m_eff           = p_.mass[b];
          rotate_into_tangent_plane(xi[s], c.n);
          const unsigned     m   = p_.material[s];
          const ContactLaw  &law = laws_->of(m, laws_->n_materials);
          const ContactForce f   = law.force(laws_->wall_pair(m), c, xi[s]);
          wall_w2max_   = std::max(wall_w2max_, law.normal_stiffness(laws_->wall_pair(m), c.delta, c.R_eff) / c.m_eff);
          wall_overlap_ = std::max(wall_overlap_, c.delta / R);
          const Vec3         fw  = f.fn * c.n + f.ft; // on the wall
          force_[b] -= fw;
          torque_[b] -= br.cross(fw);
          total += fw;
        }
      w_.force[w] = total;
    }
}

void DemStepper::check_contacts() const
{
  // The walls' contacts as of the last force evaluation, the pairs' now.
  double w2max = wall_w2max_, worst_overlap = wall_overlap_;
  for (std::size_t k = 0; k < laws_->laws.size(); ++k)
    for (const PairEntry &e : list_.by_law[k])
      {
        const Vec3   d  = separation(p_, d_, e);
        const double Ri = p_.radius[e.i], Rj = p_.radius[e.j], delta = Ri + Rj - d.norm();
        if (delta <= 0.)
          continue;
        const double   R_eff = Ri * Rj / (Ri + Rj);
        const unsigned bi = p_.body[e.i], bj = p_.body[e.j];
        const double   m_eff = p_.mass[bi] * p_.mass[bj] / (p_.mass[bi] + p_.mass[bj]);
        const unsigned pair  = laws_->pair(p_.material[e.i], p_.material[e.j]);
        w2max                = std::max(w2max, laws_->laws[k]->normal_stiffness(pair, delta, R_eff) / m_eff);
        worst_overlap        = std::max(worst_overlap, delta / std::min(Ri, Rj));
      }
  const double wdt = std::sqrt(w2max) * s_.dt;
  if (wdt > 0.5)
    {
      std::ostringstream m;
      m << "DEM: the time step " << s_.dt << " s does not resolve the stiffest contact (omega dt = " << wdt
        << " > 0.5, omega^2 = k_n(delta)/m_eff): set subsection DEM, parameter 'Time step' below "
        << 0.5 / std::sqrt(w2max) << " s (or raise 'Steps per contact time')";
      throw NumericalError(m.str());
    }
  if (worst_overlap > 1.)
    {
      std::ostringstream m;
      m << "DEM: a contact overlaps by " << worst_overlap
        << " times the smaller sphere's radius (> 1: its centre is inside the other sphere or beyond a wall): the contact stiffness "
           "is too small for the load (raise the law's stiffness or lower the pressure/strain)";
      throw NumericalError(m.str());
    }
}
} // namespace softgrains
