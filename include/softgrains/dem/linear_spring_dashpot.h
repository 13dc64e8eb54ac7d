#pragma once
// Linear spring-dashpot contact with a tangential spring and a Coulomb slider (Luding 2008,
// Granular Matter 10, 235, Sec. 2; the law of seed 002, Göncü & Luding, Table 1):
//   f_n = k_n delta - gamma_n v_n,
//   xi <- xi + v_t dt,  f_t = -k_t xi - gamma_t v_t,  |f_t| <= mu |f_n| (then xi = -(f_t + gamma_t v_t) / k_t).
// With absolute damping gamma is in kg/s (Göncü & Luding); with "effective mass" damping the
// coefficients are per unit effective mass, gamma = m_eff gamma' [1/s] (LAMMPS gran/hooke/history).
// A binary collision then lasts t_c = pi / omega, omega = sqrt(k_n/m_eff - eta^2), eta = gamma_n / (2 m_eff),
// and its restitution coefficient is e_n = exp(-eta t_c) (Luding 2008, Eq. 4-5).
// A pair of zero friction never runs the tangential part (its spring stays zero).
#include <softgrains/dem/contact_loop.h>

namespace softgrains
{
class LinearSpringDashpot : public ContactLawLoop<LinearSpringDashpot>
{
public:
  struct Constants
  {
    double kn = 1e5;           ///< N/m
    double kt_ratio = 0.2;     ///< k_t / k_n (Göncü & Luding: 1/5)
    bool   per_mass = false;   ///< gamma per unit effective mass (1/s) rather than absolute (kg/s)
    double gamma_n = 0., gamma_t = 0.;
  };
  explicit LinearSpringDashpot(const Constants &c) : k_(c) {}

  static void declare_parameters(dealii::ParameterHandler &prm);
  static std::shared_ptr<ContactLaw> parse_parameters(dealii::ParameterHandler &prm, const std::string &file);

  std::string name() const override { return "linear spring-dashpot"; }
  void        set_materials(const MaterialTable &materials, const std::string &file) override;
  double      normal_stiffness(unsigned, double, double) const override { return k_.kn; }
  double      contact_time(unsigned pair, double m_eff, double R_eff) const override;
  double      stress_scale(unsigned, double r) const override { return k_.kn / (2. * r); }
  void        scale_tangential_stiffness(double f) override { k_.kt_ratio *= f; }
  double      elastic_energy(unsigned pair, double delta, double R_eff, const Vec3 &xi) const override;
  std::string describe(unsigned pair, double m_eff, double R_eff) const override;

  [[gnu::always_inline]] ContactForce force_inline(unsigned pair, const ContactPoint &c, Vec3 &xi) const
  {
    ContactForce f;
    const double gn = k_.per_mass ? k_.gamma_n * c.m_eff : k_.gamma_n;
    f.fn            = k_.kn * c.delta - gn * c.vn;
    const double mu = mu_[pair];
    if (mu == 0.)
      return f;
    const double gt = k_.per_mass ? k_.gamma_t * c.m_eff : k_.gamma_t, kt = k_.kn * k_.kt_ratio;
    xi += c.vt * c.dt;
    f.ft               = -kt * xi - gt * c.vt;
    const double fmax  = mu * std::abs(f.fn), ft2 = f.ft.squaredNorm();
    if (ft2 > fmax * fmax)
      {
        f.ft *= fmax / std::sqrt(ft2);
        xi        = -(f.ft + gt * c.vt) / kt;
        f.sliding = true;
      }
    return f;
  }

  const Constants &constants() const { return k_; }

private:
  Constants           k_;
  std::vector<double> mu_; ///< per material pair
};
} // namespace softgrains
