// Newton inside the Moreau–Jean step converges quadratically with the consistent tangent,
// nearly incompressible (nu = 0.4999) included. Reference: Newton's method on a smooth
// residual with its exact Jacobian: e_{k+1} <= C e_k^2 near the solution. A free grain
// (no contact: the residual is smooth) released from a stretched isochoric state (stretch
// 1.05) takes one implicit step; the printed history is the position change of
// each iteration relative to the diameter. C = 100 / d-units is generous: quadratic
// convergence from e = 1e-2 reaches 1e-8 in two iterations, linear convergence never satisfies
// it. The step is short (1e-7 s) because a free pre-stressed grain's tangent is indefinite
// in its rotation modes (geometric stiffness ~ -stress), and M + h^2 K_t must stay positive
// definite (docs/design.md).
#include <softgrains/nscd/moreau_jean.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

using namespace softgrains;

TEST(Newton, QuadraticConvergenceNearIncompressible)
{
  for (const char *mesh : {"disk_q48", "disk_q192"})
    {
      Scene s;
      s.materials = MaterialTable({Material{1000., 0.}}, FrictionRule::geometric, 0.);
      const auto t = MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/" + mesh + ".msh");
      s.deformable.emplace_back(t, 0, Vec2::Zero(), 0.5e-3, 0, NeoHookean::from_young_poisson(1e7, 0.4999), 1000.,
                                choose_factorisation(t->n_dofs(), std::getenv("DENSE") ? 100000 : 100));
      DeformableGrain &g = s.deformable[0];
      for (unsigned a = 0; a < t->n_nodes(); ++a)
        {
          const Vec2 X = g.reference(a);
          g.u.segment<2>(2 * a) = Vec2(0.05 * X.x(), (1. / 1.05 - 1.) * X.y());
        }
      s.finalize();
      MoreauJean mj(s, TimeSettings{1e-7, 1., 1e-5}, NlgsSettings{}, NewtonSettings{1e-13, 30, 0});
      mj.step();
      const auto &e = mj.newton_history();
      std::printf("%s Newton history (h theta |dv| / d):", mesh);
      for (double x : e)
        std::printf(" %.2e", x);
      std::printf("\n");
      ASSERT_GE(e.size(), 3u);
      EXPECT_LE(e.size(), 10u);
      for (unsigned k = 0; k + 1 < e.size(); ++k)
        if (e[k] < 1e-2 && e[k + 1] > 1e-10) // below 1e-10: round-off floor (1e-16 x kappa/mu x DOFs)
          {
            EXPECT_LT(e[k + 1], 100. * e[k] * e[k]) << "iteration " << k + 1;
          }
    }
}
