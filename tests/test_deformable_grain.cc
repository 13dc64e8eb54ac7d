// The finite-element grain, checked against independent references:
//  * template: the scaled mesh has area pi R^2 (by construction of the scaling) and a closed
//    counter-clockwise boundary; the consistent mass sums to rho * area (partition of unity);
//  * consistency: internal force = dE/du and tangent = df/du by central finite differences
//    (relative error 1e-6: O(eps^2) truncation with eps = 1e-6 R on a strongly deformed state);
//  * objectivity (frame indifference of neo-Hookean): a rigid motion with large rotations
//    (0.3, pi/2, pi, 5 rad) and a translation gives zero energy and force to round-off (1e-8,
//    see below) and keeps
//    the area;
//  * patch test: a homogeneous deformation gives zero force at every interior node;
//  * incompressibility: nu = 0.4999 under a homogeneous volumetric compression costs
//    kappa/mu ~ 5000 times the energy of an isochoric stretch of the same size.
// Each on both elements: the Q1/P0 grain (disk_q48) and the P1 triangle grain on the same nodes
// (disk_t96).
#include <softgrains/grains/deformable_grain.h>
#include <softgrains/nscd/contact_block.h>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

using namespace softgrains;

namespace
{
std::shared_ptr<const MeshTemplate> mesh(const std::string &name)
{
  return MeshTemplate::load(std::string(SOFTGRAINS_SOURCE_DIR) + "/meshes/" + name + ".msh");
}

class Grain : public ::testing::TestWithParam<const char *>
{
protected:
  DeformableGrain make(double nu = 0.3) const
  {
    return DeformableGrain(mesh(GetParam()), 0, Vec2(0.1, -0.2), 1e-3, 0, NeoHookean::from_young_poisson(1e7, nu),
                           1000., Factorisation::dense);
  }
};

Eigen::VectorXd affine(const DeformableGrain &g, const Mat2 &A, const Vec2 &t)
{
  // u = (A - I)(X - c) + t about the centre c = (0.1, -0.2).
  Eigen::VectorXd u(g.n_dofs());
  for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
    {
      const Vec2 X = g.reference(a) - Vec2(0.1, -0.2);
      u.segment<2>(2 * a) = (A - Mat2::Identity()) * X + t;
    }
  return u;
}
} // namespace

TEST_P(Grain, TemplateAreaBoundaryMass)
{
  const auto t = mesh(GetParam());
  const bool p1 = t->element == MeshTemplate::Element::p1;
  EXPECT_EQ(t->n_nodes(), 57u);
  EXPECT_EQ(t->cells.size(), p1 ? 96u : 48u);
  EXPECT_EQ(t->nodes_per_cell(), p1 ? 3u : 4u);
  EXPECT_EQ(t->boundary.size(), 16u);
  EXPECT_NEAR(t->area * t->area_scale * t->area_scale, M_PI, 1e-12);
  double signed_area = 0.;
  for (unsigned k = 0; k < t->boundary.size(); ++k)
    signed_area += 0.5 * cross(t->X[t->boundary[k]], t->X[t->boundary[(k + 1) % t->boundary.size()]]);
  EXPECT_NEAR(signed_area, t->area, 1e-12) << "counter-clockwise, closed";
  EXPECT_NEAR(Eigen::VectorXd(t->mass * Eigen::VectorXd::Ones(t->n_nodes())).sum(), t->area, 1e-12);
}

TEST_P(Grain, ForceAndTangentMatchFiniteDifferences)
{
  const DeformableGrain g = make(0.45);
  Mat2                  A;
  A << 0.8, 0.25, -0.1, 1.1;
  std::mt19937                           rng(1);
  std::uniform_real_distribution<double> U(-1., 1.);
  Eigen::VectorXd                        u = affine(g, A, Vec2(1e-4, 0.));
  for (int k = 0; k < u.size(); ++k)
    u(k) += 2e-5 * U(rng); // not homogeneous
  Eigen::VectorXd f;
  Eigen::MatrixXd K;
  g.evaluate(u, &f, &K, nullptr);
  const double eps = 1e-9;
  double       ferr = 0., fscale = f.cwiseAbs().maxCoeff(), kerr = 0., kscale = K.cwiseAbs().maxCoeff();
  for (int i = 0; i < u.size(); ++i)
    {
      Eigen::VectorXd up = u, um = u, fp, fm;
      up(i) += eps;
      um(i) -= eps;
      const double ep = g.evaluate(up, &fp, nullptr, nullptr).energy, em = g.evaluate(um, &fm, nullptr, nullptr).energy;
      ferr = std::max(ferr, std::abs((ep - em) / (2 * eps) - f(i)));
      kerr = std::max(kerr, ((fp - fm) / (2 * eps) - K.col(i)).cwiseAbs().maxCoeff());
    }
  EXPECT_LT(ferr / fscale, 1e-6);
  EXPECT_LT(kerr / kscale, 1e-6);
  EXPECT_LT((K - K.transpose()).cwiseAbs().maxCoeff() / kscale, 1e-12) << "hyperelastic: symmetric";
  // The sparse path assembles into the template's pattern: same matrix.
  std::vector<double> values;
  g.evaluate(u, nullptr, nullptr, &values);
  Eigen::SparseMatrix<double> Ks = g.mesh().pattern;
  std::copy(values.begin(), values.end(), Ks.valuePtr());
  EXPECT_LT((Eigen::MatrixXd(Ks) - K).cwiseAbs().maxCoeff() / kscale, 1e-14);
}

TEST_P(Grain, ObjectiveUnderLargeRotations)
{
  const DeformableGrain g  = make(0.4999);
  const double          A0 = M_PI * 1e-6;
  for (double angle : {0.3, M_PI / 2, M_PI, 5.})
    {
      Mat2 R;
      R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
      Eigen::VectorXd f;
      const auto      ev = g.evaluate(affine(g, R, Vec2(3e-3, -1e-3)), &f, nullptr, nullptr);
      // Scale of the force: mu * R (N/m); energy scale mu R^2. Round-off: F is a sum of terms
      // ~ (3R + R)/h_cell ~ 10 that cancel to O(1), so J carries ~1e-14 of error, which
      // kappa/mu = 5000 (nu = 0.4999) turns into ~1e-10 mu R of force; 1e-8 leaves margin and
      // still fails by 8 orders of magnitude for a non-objective law.
      EXPECT_LT(f.cwiseAbs().maxCoeff() / (3.3e6 * 1e-3), 1e-8) << angle;
      EXPECT_LT(std::abs(ev.energy) / (3.3e6 * 1e-6), 1e-10) << angle;
      EXPECT_NEAR(ev.area / A0, 1., 1e-12) << angle;
    }
}

TEST(NeoHookean, FusedEvaluationMatchesReference)
{
  const NeoHookean law = NeoHookean::from_young_poisson(1e7, 0.4999);
  Mat2             F;
  F << 0.9, 0.3, -0.2, 1.2;
  double psi;
  Mat2   P;
  Mat4   A;
  law.evaluate(F, psi, P, &A);
  EXPECT_NEAR(psi, law.psi_iso(F), 1e-9 * std::abs(law.psi_iso(F)));
  EXPECT_LT((P - law.P_iso(F)).norm(), 1e-12 * law.P_iso(F).norm());
  EXPECT_LT((A - law.A_iso(F)).norm(), 1e-12 * law.A_iso(F).norm());
}

TEST_P(Grain, PatchTest)
{
  const DeformableGrain g = make(0.3);
  Mat2                  A;
  A << 0.9, 0.2, 0.05, 1.05;
  Eigen::VectorXd f;
  g.evaluate(affine(g, A, Vec2::Zero()), &f, nullptr, nullptr);
  std::vector<char> on_boundary(g.mesh().n_nodes(), 0);
  for (unsigned a : g.mesh().boundary)
    on_boundary[a] = 1;
  double interior = 0., scale = f.cwiseAbs().maxCoeff();
  for (unsigned a = 0; a < g.mesh().n_nodes(); ++a)
    if (!on_boundary[a])
      interior = std::max(interior, f.segment<2>(2 * a).norm());
  EXPECT_GT(scale, 0.);
  EXPECT_LT(interior / scale, 1e-10);
}

TEST_P(Grain, NearIncompressibleVolumetricStiffness)
{
  const DeformableGrain g = make(0.4999);
  Mat2                  vol = 0.99 * Mat2::Identity(), iso;
  iso << 1.01, 0., 0., 1. / 1.01;
  const double ev = g.evaluate(affine(g, vol, Vec2::Zero()), nullptr, nullptr, nullptr).energy;
  const double ei = g.evaluate(affine(g, iso, Vec2::Zero()), nullptr, nullptr, nullptr).energy;
  EXPECT_GT(ev / ei, 1000.);
}

TEST(NeoHookean, InverseCubeRootIsExactToRoundOff)
{
  // inv_cbrt replaces 1 / std::cbrt(J) in the assembly: it must agree to round-off on the
  // Newton branch (|J - 1| <= 0.25) and at its edges, and fall back outside.
  double worst = 0.;
  for (double J = 0.5; J <= 2.0; J += 1e-4)
    worst = std::max(worst, std::abs(inv_cbrt(J) * std::cbrt(J) - 1.));
  std::printf("worst relative error of inv_cbrt on [0.5, 2]: %.2e\n", worst);
  EXPECT_LT(worst, 1e-15);
}

TEST_P(Grain, PrestressedRotationModeLimitsTheStep)
{
  // Under a mean in-plane stress sigma_m < 0 the linearised rotation dU = theta e_z x (x - c)
  // has no material stiffness and the geometric stiffness theta^2 tr(sigma) a, while its mass
  // is theta^2 rho pi R^4 / 2. So M + h^2 K_t loses positive definiteness at
  //   h* = R sqrt(rho / (4 |sigma_m|)) (a = A0 to 1e-4 here),
  // the step limit behind the step cuts of the compaction runs at high pressure (docs/design.md).
  // On this 16-sided polygon with its consistent mass the threshold is at 0.977 h* (bisection),
  // hence the 10 % brackets.
  DeformableGrain g   = make(0.4999);
  const double    eps = 3e-5; // -> sigma_m about -0.1 E
  const Mat2      F   = (1. - eps) * Mat2::Identity();
  g.u                 = affine(g, F, Vec2::Zero());
  const NeoHookean law = NeoHookean::from_young_poisson(1e7, 0.4999);
  const double     J   = F.determinant();
  const Mat2 P = law.P_iso(F) + law.kappa * NeoHookean::dU(J) * J * F.inverse().transpose();
  const Mat2 sigma = P * F.transpose() / J;
  const double sigma_m = 0.5 * sigma.trace();
  ASSERT_LT(sigma_m, -0.05e7);
  const double h_star = 1e-3 * std::sqrt(1000. / (4. * std::abs(sigma_m)));
  std::printf("sigma_m / E = %.4f, h* = %.3e s\n", sigma_m / 1e7, h_star);
  EXPECT_TRUE(g.iteration_matrix_positive_definite(0.9 * h_star, 1.));
  EXPECT_FALSE(g.iteration_matrix_positive_definite(1.1 * h_star, 1.));
  // The probe leaves the grain as it was.
  EXPECT_EQ(g.u, affine(g, F, Vec2::Zero()));
  // Unstressed, the same steps are fine.
  g.u.setZero();
  EXPECT_TRUE(g.iteration_matrix_positive_definite(10. * h_star, 1.));
}

INSTANTIATE_TEST_SUITE_P(Elements, Grain, ::testing::Values("disk_q48", "disk_t96"));

TEST_P(Grain, AreaPreservingModesCountTheElementsConstraints)
{
  // Why the P1 grain locks and the Q1/P0 grain does not (docs/design.md, "Grain elements"). In
  // the reference state the volumetric stiffness is K_vol = kappa U''(1) sum_c g_c g_c^T / A_c,
  // one rank-one term per cell (g_c = A_c dJ~_c/du: one constraint per cell). The modes a nearly
  // incompressible grain can take without stiffening with kappa are null(K_vol): at least
  // n_dofs - n_cells of them, the rigid motions among them. Counting argument, independent of the
  // assembly: P1 on 57 nodes and 96 triangles keeps at least 114 - 96 = 18 (15 beyond the three
  // rigid ones); Q1/P0 on 48 quadrilaterals at least 66. A fully integrated Q1 (4 constraints per
  // cell) would keep only the rigid motions.
  const DeformableGrain g = make(0.4999);
  NeoHookean            iso_law = NeoHookean::from_young_poisson(1e7, 0.4999);
  iso_law.kappa                 = 0.;
  const DeformableGrain iso(mesh(GetParam()), 0, Vec2(0.1, -0.2), 1e-3, 0, iso_law, 1000., Factorisation::dense);
  Eigen::MatrixXd K, Kiso;
  g.evaluate(Eigen::VectorXd::Zero(g.n_dofs()), nullptr, &K, nullptr);
  iso.evaluate(Eigen::VectorXd::Zero(g.n_dofs()), nullptr, &Kiso, nullptr);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> vol(K - Kiso);
  const double                                         top = vol.eigenvalues().cwiseAbs().maxCoeff();
  unsigned                                             free_modes = 0;
  for (int k = 0; k < vol.eigenvalues().size(); ++k)
    free_modes += std::abs(vol.eigenvalues()(k)) < 1e-9 * top;
  const unsigned bound = g.n_dofs() - g.mesh().cells.size();
  std::printf("%s: %u area-preserving modes (n_dofs - n_cells = %u)\n", g.mesh().name.c_str(), free_modes, bound);
  // On these meshes the cell constraints are independent: exactly the bound (a wrong volumetric
  // assembly, e.g. 4 points per Q1 cell, or a rank-deficient one, changes the count).
  EXPECT_EQ(free_modes, bound);
}

class Factorisations : public ::testing::TestWithParam<const char *>
{
};

TEST_P(Factorisations, MumpsEqualsEigenLdltAndSeesTheSameIndefiniteness)
{
  // The one-large-grain path (PETSc + MUMPS, grains/distributed_factorisation.h) against the
  // sparse LDLT: two direct factorisations of the same K^ = M + h^2 K_t. On a strained,
  // perturbed state the Newton free velocity and the boundary compliance agree to 1e-9
  // relative (K^ at h = 1e-5 s is mass-dominated, condition about 1e3: round-off is ~1e-13).
  // The positive-definiteness test (MUMPS' inertia against the LDLT's pivots) switches at the
  // same step size as the prestressed rotation mode of PrestressedRotationModeLimitsTheStep.
  const NeoHookean law = NeoHookean::from_young_poisson(1e7, 0.4999);
  DeformableGrain  a(mesh(GetParam()), 0, Vec2(0.1, -0.2), 1e-3, 0, law, 1000., Factorisation::sparse);
  DeformableGrain  b(mesh(GetParam()), 0, Vec2(0.1, -0.2), 1e-3, 0, law, 1000., Factorisation::mumps);
  ASSERT_TRUE(b.distributed());
  Mat2 F;
  F << 1.01, 0.01, 0., 1. / 1.01; // isochoric: a volumetric strain would load it far past h* at nu = 0.4999
  std::mt19937                           rng(7);
  std::uniform_real_distribution<double> U(-1., 1.);
  Eigen::VectorXd                        du(a.n_dofs()), v(a.n_dofs());
  for (Eigen::Index k = 0; k < du.size(); ++k)
    du[k] = 1e-10 * U(rng), v[k] = 1e-3 * U(rng);
  a.u = b.u = affine(a, F, Vec2::Zero()) + du;
  a.v = b.v = v;
  a.begin_step(1e-5, 1., Vec2(0., -9.81));
  b.begin_step(1e-5, 1., Vec2(0., -9.81));
  const Eigen::VectorXd va = a.newton_free_velocity(v), vb = b.newton_free_velocity(v);
  const double          dv = (va - vb).norm() / va.norm();
  a.keep_iteration_matrix();
  b.keep_iteration_matrix();
  const double dc = (a.boundary_compliance() - b.boundary_compliance()).norm() / a.boundary_compliance().norm();
  std::printf("%s: MUMPS against LDLT: free velocity %.2e, boundary compliance %.2e (relative)\n", GetParam(), dv, dc);
  EXPECT_LT(dv, 1e-9);
  EXPECT_LT(dc, 1e-9);
  EXPECT_EQ(b.boundary_compliance().cols(), 2 * Eigen::Index(b.mesh().boundary.size()));
  // The block of the inverse at some boundary nodes (MUMPS' selected entries of the inverse,
  // what a contact condensation of a distributed grain uses) against unit-column solves.
  std::vector<unsigned> dofs;
  for (unsigned s = 0; s < b.mesh().boundary.size(); s += 3)
    dofs.push_back(2 * b.mesh().boundary[s]), dofs.push_back(2 * b.mesh().boundary[s] + 1);
  std::sort(dofs.begin(), dofs.end());
  const Eigen::MatrixXd Ia = a.inverse_block(dofs), Ib = b.inverse_block(dofs);
  const double          di = (Ia - Ib).norm() / Ia.norm();
  std::printf("%s: block of the inverse at %zu DOFs: %.2e (relative)\n", GetParam(), dofs.size(), di);
  EXPECT_LT(di, 1e-9);
  EXPECT_LT((b.solve(v) - a.solve(v)).norm() / a.solve(v).norm(), 1e-9); // a solve after it still works

  // The same threshold as the sparse path (h* of the prestressed rotation mode).
  const double eps = 3e-5;
  a.u = b.u = affine(a, (1. - eps) * Mat2::Identity(), Vec2::Zero());
  a.v.setZero(), b.v.setZero();
  const double J = (1. - eps) * (1. - eps);
  const Mat2   Fc = (1. - eps) * Mat2::Identity();
  const Mat2   P  = law.P_iso(Fc) + law.kappa * NeoHookean::dU(J) * J * Fc.inverse().transpose();
  const double sigma_m = 0.5 * (P * Fc.transpose() / J).trace();
  const double h_star  = 1e-3 * std::sqrt(1000. / (4. * std::abs(sigma_m)));
  for (double f : {0.9, 1.1, 10.})
    EXPECT_EQ(b.iteration_matrix_positive_definite(f * h_star, 1.), a.iteration_matrix_positive_definite(f * h_star, 1.))
      << "h = " << f << " h*";
  EXPECT_TRUE(b.iteration_matrix_positive_definite(0.9 * h_star, 1.));
  EXPECT_FALSE(b.iteration_matrix_positive_definite(1.1 * h_star, 1.));
}

TEST_P(Factorisations, DistributedGrainCondensesWithoutFormingG)
{
  // A contact block of a distributed grain (W from the block of the inverse at the rows' nodes,
  // velocity by a solve: ContactBlock::implicit) against the same block of the LDLT grain
  // (G = K^-1 H^T formed): W, and the velocity after impulses, to 1e-9 relative.
  const NeoHookean law = NeoHookean::from_young_poisson(1e7, 0.4999);
  DeformableGrain  a(mesh(GetParam()), 0, Vec2(0.1, -0.2), 1e-3, 0, law, 1000., Factorisation::sparse);
  DeformableGrain  b(mesh(GetParam()), 0, Vec2(0.1, -0.2), 1e-3, 0, law, 1000., Factorisation::mumps);
  a.begin_step(1e-5, 1., Vec2(0., -9.81));
  b.begin_step(1e-5, 1., Vec2(0., -9.81));
  const Eigen::VectorXd v  = Eigen::VectorXd::Zero(a.n_dofs());
  const Eigen::VectorXd va = a.newton_free_velocity(v), vb = b.newton_free_velocity(v);
  ContactBlock          A, B;
  const auto           &bnd = a.mesh().boundary;
  for (unsigned s = 0; s + 1 < bnd.size(); s += 5) // node rows and segment rows (two nodes)
    {
      ContactBlock::Row row;
      const double      phi = 0.3 * s;
      row.n = Vec2(std::cos(phi), std::sin(phi)), row.t = Vec2(-std::sin(phi), std::cos(phi));
      row.node[0] = bnd[s];
      if (s % 2 == 0)
        row.n_nodes = 2, row.node[1] = bnd[s + 1], row.weight[0] = -0.7, row.weight[1] = -0.3;
      A.add_row(row), B.add_row(row);
    }
  A.condense(a, va);
  B.condense(b, vb);
  ASSERT_EQ(B.implicit, &b);
  EXPECT_EQ(B.G.size(), 0);
  const double dw = (A.W - B.W).norm() / A.W.norm();
  for (unsigned k = 0; k < A.rows.size(); ++k)
    A.apply(k, 1e-6 * (k + 1), -2e-7 * k), B.apply(k, 1e-6 * (k + 1), -2e-7 * k);
  const Eigen::VectorXd wa = A.velocity(va), wb = B.velocity(vb);
  const double          dv = (wa - wb).norm() / (wa - va).norm();
  std::printf("%s: %zu rows: W %.2e, velocity change %.2e (relative)\n", GetParam(), A.rows.size(), dw, dv);
  EXPECT_LT(dw, 1e-9);
  EXPECT_LT(dv, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Elements, Factorisations, ::testing::Values("disk_q192", "disk_t384"));
