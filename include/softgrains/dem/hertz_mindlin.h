#pragma once
// Hertz-Mindlin "no-slip" contact with the tangential history (seed 003, Eq. 1-2; the law of
// LAMMPS' pair_style granular hertz/material + tangential mindlin + damping tsuji):
//   a = sqrt(R* delta),  f_n = 4/3 E* a delta - eta_n v_n,  eta_n = alpha(e) sqrt(m_eff 4/3 E* a),
//   xi <- xi + v_t dt,  k_t = 8 G* a,  f_t = -k_t xi - eta_t v_t,  eta_t = r_t eta_n,  |f_t| <= mu |f_n|,
// with 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j, 1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j,
// G = E / (2 (1 + nu)) (Johnson 1985, §4 and §7). This damping gives a restitution e that does
// not depend on the impact velocity: in units of the collision, y'' = -y^1.5 - alpha y^0.25 y',
// so e is a function of alpha alone. "exact" damping solves that equation for the alpha of the
// given e (restitution_alpha); "tsuji" takes Tsuji, Tanaka & Ishida's (1992) polynomial fit of
// alpha(e), as LAMMPS' damping tsuji does (it gives e = 0.853 for 0.8 and 0.616 for 0.5: measured,
// tests/test_dem_contact.cc).
// The collision of two bodies at velocity v lasts t_c = 2.868 (m_eff^2 / (R* E*^2 v))^(1/5)
// (undamped; Johnson 1985, Eq. 11.24).
#include <softgrains/dem/contact_loop.h>

namespace softgrains
{
class HertzMindlin : public ContactLawLoop<HertzMindlin>
{
public:
  struct Constants
  {
    std::vector<double> young{1e7}, poisson{0.3}; ///< per grain material (one value: all)
    double wall_young = 0., wall_poisson = 0.3;   ///< 0: the walls are rigid (E_wall = infinity)
    double restitution = 0.5;                     ///< e in (0, 1]
    bool   tsuji = false;                         ///< alpha from Tsuji's fit (LAMMPS) rather than exact
    double tangential_damping_ratio = 1.;         ///< eta_t / eta_n
    double reference_velocity = 1.;               ///< m/s: the impact velocity of contact_time()
  };
  explicit HertzMindlin(const Constants &c) : k_(c) {}

  static void declare_parameters(dealii::ParameterHandler &prm);
  static std::shared_ptr<ContactLaw> parse_parameters(dealii::ParameterHandler &prm, const std::string &file);
  /// Tsuji's alpha(e): eta_n = alpha sqrt(m_eff k), for 0 < e <= 1 (alpha(1) = 0).
  static double tsuji_alpha(double e);
  /// The alpha whose collision has the restitution e, 0 < e <= 1 (the equation above, RK4 and
  /// bisection; e of alpha to 1e-6).
  static double restitution_alpha(double e);
  /// The restitution of the damping alpha (the equation above, integrated by RK4).
  static double restitution_of(double alpha);

  std::string name() const override { return "Hertz-Mindlin"; }
  void        set_materials(const MaterialTable &materials, const std::string &file) override;
  double      normal_stiffness(unsigned pair, double delta, double R_eff) const override;
  double      contact_time(unsigned pair, double m_eff, double R_eff) const override;
  double      stress_scale(unsigned pair, double) const override { return pair_[pair].E; }
  void        scale_tangential_stiffness(double f) override { kt_scale_ *= f; }
  double      elastic_energy(unsigned pair, double delta, double R_eff, const Vec3 &xi) const override;
  std::string describe(unsigned pair, double m_eff, double R_eff) const override;

  struct PairConstants
  {
    double E = 0., G = 0., mu = 0.; ///< E*, G*, friction
  };
  const PairConstants &pair_constants(unsigned pair) const { return pair_[pair]; }

  [[gnu::always_inline]] ContactForce force_inline(unsigned pair, const ContactPoint &c, Vec3 &xi) const
  {
    ContactForce         f;
    const PairConstants &k    = pair_[pair];
    const double         a    = std::sqrt(c.R_eff * c.delta);
    const double         knf  = 4. / 3. * k.E * a;
    const double         eta  = alpha_ * std::sqrt(c.m_eff * knf);
    f.fn                      = knf * c.delta - eta * c.vn;
    if (k.mu == 0.)
      return f;
    const double kt = 8. * kt_scale_ * k.G * a, etat = k_.tangential_damping_ratio * eta;
    xi += c.vt * c.dt;
    f.ft              = -kt * xi - etat * c.vt;
    const double fmax = k.mu * std::abs(f.fn), ft2 = f.ft.squaredNorm();
    if (ft2 > fmax * fmax)
      {
        f.ft *= fmax / std::sqrt(ft2);
        xi        = -(f.ft + etat * c.vt) / kt;
        f.sliding = true;
      }
    return f;
  }

private:
  Constants                  k_;
  double                     alpha_ = 0.;
  double                     kt_scale_ = 1.; ///< scale_tangential_stiffness
  std::vector<PairConstants> pair_;
};
} // namespace softgrains
