// The reduced Cantor 2020 study (cases/cantor2020/reduced.prm: 200 grains, disk_q48, 16
// levels from P/E = 1e-5 to 0.5), one grain friction per run (MU, default 0.4). Opt-in
// (label "study", about 10 minutes): scripts/test.sh -L study. Issue #4's checks:
//  * phi increases with P and stays below 1 (a compressed packing of incompressible grains);
//  * the Z-phi law fits with alpha in 0.35-0.65 (paper: 0.5);
//  * Eq. 6 (b of disk_q48's calibration) fits phi(P) with R^2 > 0.98;
//  * statics: P_sigma = P within 1 % at every stable state;
//  * the radical Voronoi cells tile the box: areas sum to the box area within 1e-6;
//  * the mean Voronoi strain <eps_c,l> follows eps_v within 1 % where eps_v > 0.01, once the
//    grains' own volume change is taken out (the cells tile the box, whose strain is eps_v plus
//    solid_strain: 0 for the paper's incompressible grains, up to 3e-3 at nu = 0.499; without
//    it the top state is 1.0-1.4 % off, with it 0.3 %).
#include <softgrains/drivers/case_runner.h>
#include <softgrains/drivers/compaction_driver.h>
#include <softgrains/io/parameters.h>
#include <softgrains/observables/compaction_fits.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

using namespace softgrains;

TEST(Cantor2020Reduced, CompactionLawAndObservables)
{
  const std::string mu = std::getenv("MU") ? std::getenv("MU") : "0.4";
  const RunParameters p =
    read_parameters(std::string(SOFTGRAINS_SOURCE_DIR) + "/cases/cantor2020/reduced.prm", {"Materials/Grain friction=" + mu});
  Scene              s = prepared_scene(p, initial_sample(p), std::cout); // with its rigid preparation
  MoreauJean         mj(s, p.time, p.contact_solver, p.newton);
  CompactionDriver   drv(s, mj, p.compaction, p.observables, std::cout);
  const auto         states = drv.run();
  ASSERT_FALSE(states.empty());
  std::vector<double> phi, Z, P;
  double              phi_prev = 0.;
  for (const StableState &st : states)
    {
      std::printf("P/E %.3g phi %.5f Z* %.3f P_sigma/P %.5f eps_v %.4f <eps_c> %.4f K/E %.4g stable %d\n", st.P_over_E,
                  st.obs.phi, st.obs.Z_star, st.obs.P_sigma / st.P, st.eps_v, st.voronoi_strain, st.K_over_E, st.stable);
      EXPECT_TRUE(st.stable) << st.P_over_E;
      EXPECT_GT(st.obs.phi, phi_prev) << st.P_over_E;
      EXPECT_LT(st.obs.phi, 1.);
      EXPECT_NEAR(st.obs.P_sigma / st.P, 1., 0.01) << st.P_over_E;
      EXPECT_NEAR(st.obs.voronoi_total / (st.obs.box_hi - st.obs.box_lo).prod(), 1., 1e-6);
      if (st.eps_v > 0.01)
        {
          EXPECT_NEAR((st.voronoi_strain - solid_strain(st, states.front())) / st.eps_v, 1., 0.01) << st.P_over_E;
        }
      phi_prev = st.obs.phi;
      phi.push_back(st.obs.phi), Z.push_back(st.obs.Z_star), P.push_back(st.P_over_E);
    }
  const ZPhiFit z = fit_z_phi(phi, Z);
  const Eq6Fit  f = fit_eq6(phi, P, p.observables.single_grain_b, z);
  std::printf("mu %s: phi0 %.4f Z0 %.3f k %.3f alpha %.3f (R^2 %.3f); Eq. 6 phi_max %.4f R^2 %.4f; %lu steps\n", mu.c_str(),
              z.phi0, z.Z0, z.k, z.alpha, z.r2, f.phi_max, f.r2, mj.steps());
  EXPECT_GT(z.alpha, 0.35);
  EXPECT_LT(z.alpha, 0.65);
  EXPECT_GT(f.r2, 0.98);
}
