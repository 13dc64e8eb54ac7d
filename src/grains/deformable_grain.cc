#include <softgrains/grains/deformable_grain.h>

#include <softgrains/grains/distributed_factorisation.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace softgrains
{
namespace
{
/// d2J/dF2 on (F00, F01, F10, F11): J = F00 F11 - F01 F10 is quadratic in F.
Mat4 d2J()
{
  Mat4 D = Mat4::Zero();
  D(0, 3) = D(3, 0) = 1.;
  D(1, 2) = D(2, 1) = -1.;
  return D;
}
} // namespace

DeformableGrain::DeformableGrain(std::shared_ptr<const MeshTemplate> mesh, std::uint64_t id, const Vec2 &centre,
                                 double radius, unsigned material, const NeoHookean &law, double density,
                                 Factorisation factorisation, double orientation)
  : mesh_(std::move(mesh)), id_(id), material_(material), radius_(radius), scale_(radius * mesh_->area_scale),
    density_(density), centre0_(centre), law_(law), factorisation_(factorisation)
{
  Q_ << std::cos(orientation), -std::sin(orientation), std::sin(orientation), std::cos(orientation);
  u = Eigen::VectorXd::Zero(n_dofs());
  v = Eigen::VectorXd::Zero(n_dofs());
  mass_total_   = density * scale_ * scale_ * mesh_->area;
  base_density_ = density;
}

void DeformableGrain::set_mass_scale(double s)
{
  const double density = base_density_ * s;
  if (density == density_)
    return;
  density_    = density;
  mass_total_ = density * scale_ * scale_ * mesh_->area;
  drop_iteration_matrix();
}

DeformableGrain::Evaluation DeformableGrain::evaluate(const Eigen::VectorXd &uu, Eigen::VectorXd *f_int,
                                                      Eigen::MatrixXd *K_dense, std::vector<double> *K_sparse) const
{
  if (mesh_->element == MeshTemplate::Element::p1)
    return evaluate_cells<3, 1>(uu, f_int, K_dense, K_sparse);
  return evaluate_cells<4, 4>(uu, f_int, K_dense, K_sparse);
}

template <unsigned NV, unsigned NQ>
DeformableGrain::Evaluation DeformableGrain::evaluate_cells(const Eigen::VectorXd &uu, Eigen::VectorXd *f_int,
                                                            Eigen::MatrixXd *K_dense, std::vector<double> *K_sparse,
                                                            const DistributedFactorisation *part) const
{
  // NV nodes and NQ points per cell (Q1/P0: 4, 4; P1: 3, 1). With one point the mean
  // dilatation is the pointwise J and this is the plain displacement formulation.
  using Nodal = Eigen::Matrix<double, NV, 2>;
  using MatN  = Eigen::Matrix<double, NV, NV>;
  using MatE  = Eigen::Matrix<double, 2 * NV, 2 * NV>;
  const MeshTemplate &m = *mesh_;
  const double        inv_s = 1. / scale_, s2 = scale_ * scale_;
  Evaluation          ev;
  ev.J_min = HUGE_VAL;
  ev.J_max = -HUGE_VAL;
  if (f_int)
    f_int->setZero(n_dofs());
  if (K_dense)
    K_dense->setZero(n_dofs(), n_dofs());
  if (K_sparse)
    K_sparse->assign(m.pattern.nonZeros(), 0.);
  static const Mat4 D2J = d2J();
  const Mat2        QT_s   = Q_.transpose() * inv_s;
  const bool        any_K = K_dense || K_sparse;

  for (unsigned c = 0; c < m.cells.size(); ++c)
    {
      const bool need_K = any_K && (!part || part->assembles(c));
      const auto &nodes = m.cells[c];
      Eigen::Matrix<double, 2, NV> x;
      for (unsigned a = 0; a < NV; ++a)
        x.col(a) = reference(nodes[a]) + uu.segment<2>(2 * nodes[a]);
      Mat2   F[NQ];
      Nodal  G[NQ];
      double J[NQ], w[NQ];
      double                      Jint = 0.;
      for (unsigned q = 0; q < NQ; ++q)
        {
          // X = centre + s Q X^, so dN/dX = Q dN/dX^ / s; F_ij = sum_a x_a,i dN_a/dX_j.
          G[q].noalias() = m.grad[c][q].template topRows<NV>() * QT_s;
          F[q].noalias() = x * G[q];
          J[q] = F[q].determinant();
          w[q] = m.JxW[c][q] * s2;
          if (!(J[q] > 0.))
            {
              ev.inverted = true;
              return ev;
            }
          ev.J_min = std::min(ev.J_min, J[q]);
          ev.J_max = std::max(ev.J_max, J[q]);
          Jint += J[q] * w[q];
        }
      const double A0 = m.cell_area[c] * s2, Jt = Jint / A0; // mean dilatation of the cell
      ev.area += Jint;
      double e = law_.kappa * A0 * NeoHookean::U(Jt);
      if (!f_int && !need_K)
        {
          for (unsigned q = 0; q < NQ; ++q)
            e += law_.psi_iso(F[q]) * w[q];
          ev.energy += e;
          continue;
        }
      // B (dF_ij/dx_ak = delta_ik g_aj, g = dN/dX) is never formed: with the nodal gradients g
      // (NV x 2) the force is fe(a, i) = sum_j P_ij g_aj, i.e. fe = P g^T, and the stiffness block
      // of displacement components (i, k) is g C_ik g^T with C_ik the 2x2 block of
      // C = A + dU d2J at rows (i, .) and columns (k, .): 192 multiply-adds per point instead
      // of 384 for B^T C B (Q1).
      Eigen::Matrix<double, 2, NV> fe = Eigen::Matrix<double, 2, NV>::Zero(), gJ = fe;
      MatN                         Kik[2][2];
      if (need_K)
        for (auto &row : Kik)
          for (MatN &k : row)
            k.setZero();
      const double dU = law_.kappa * NeoHookean::dU(Jt);
      for (unsigned q = 0; q < NQ; ++q)
        {
          double psi;
          Mat2   P;
          Mat4   A;
          law_.evaluate(F[q], psi, P, need_K ? &A : nullptr);
          e += psi * w[q];
          const Nodal &g = G[q];
          Mat2 JFiT;
          JFiT << F[q](1, 1), -F[q](1, 0), -F[q](0, 1), F[q](0, 0); // J F^-T = cofactor of F
          fe.noalias() += (w[q] * P) * g.transpose();
          gJ.noalias() += (w[q] * JFiT) * g.transpose(); // A0 dJ_tilde/dx
          if (need_K)
            {
              const Mat4 C = (A + dU * D2J) * w[q];
              for (unsigned i = 0; i < 2; ++i)
                for (unsigned k = 0; k < 2; ++k)
                  Kik[i][k].noalias() += g * C.block<2, 2>(2 * i, 2 * k) * g.transpose();
            }
        }
      ev.energy += e;
      fe += dU * gJ;
      // Back to the element's DOF order (2a + i).
      MatE Ke;
      if (need_K)
        {
          const double kv = law_.kappa * NeoHookean::d2U(Jt) / A0;
          for (unsigned i = 0; i < 2; ++i)
            for (unsigned k = 0; k < 2; ++k)
              for (unsigned a = 0; a < NV; ++a)
                for (unsigned b = 0; b < NV; ++b)
                  Ke(2 * a + i, 2 * b + k) = Kik[i][k](a, b) + kv * gJ(i, a) * gJ(k, b);
        }
      if (f_int)
        for (unsigned a = 0; a < NV; ++a)
          f_int->segment<2>(2 * nodes[a]) += fe.col(a);
      if (K_sparse && need_K)
        {
          const auto &entry = m.cell_entry[c];
          double     *val   = K_sparse->data();
          for (unsigned r = 0; r < 2 * NV; ++r)
            for (unsigned q = 0; q < 2 * NV; ++q)
              val[entry[8 * r + q]] += Ke(r, q);
        }
      if (K_dense && need_K)
        for (unsigned a = 0; a < NV; ++a)
          for (unsigned b = 0; b < NV; ++b)
            K_dense->template block<2, 2>(2 * nodes[a], 2 * nodes[b]) += Ke.template block<2, 2>(2 * a, 2 * b);
    }
  return ev;
}

std::vector<double> DeformableGrain::cell_dilatation() const
{
  const MeshTemplate &m = *mesh_;
  std::vector<double> out(m.cells.size());
  for (unsigned c = 0; c < m.cells.size(); ++c)
    {
      Eigen::Matrix<double, 2, 4> x = Eigen::Matrix<double, 2, 4>::Zero(); // a triangle's column 3 and grad row 3 are 0
      for (unsigned a = 0; a < m.nodes_per_cell(); ++a)
        x.col(a) = position(m.cells[c][a]);
      double Jint = 0.;
      for (unsigned q = 0; q < m.n_q(); ++q)
        Jint += (x * m.grad[c][q] * Q_.transpose() / scale_).determinant() * m.JxW[c][q] * scale_ * scale_;
      out[c] = Jint / (m.cell_area[c] * scale_ * scale_);
    }
  return out;
}

Vec2 DeformableGrain::centroid() const
{
  // Consistent-mass centroid: sum_ab M_ab x_b / total mass (exact area centroid for Q1 and P1).
  Eigen::VectorXd x(n_dofs());
  for (unsigned a = 0; a < mesh_->n_nodes(); ++a)
    x.segment<2>(2 * a) = position(a);
  const Eigen::VectorXd Mx = mass_times(x);
  Vec2                  c  = Vec2::Zero();
  for (unsigned a = 0; a < mesh_->n_nodes(); ++a)
    c += Mx.segment<2>(2 * a);
  return c / mass_total_;
}

Eigen::VectorXd DeformableGrain::mass_times(const Eigen::VectorXd &x) const
{
  const double    f = density_ * scale_ * scale_;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(x.size());
  for (int k = 0; k < mesh_->mass.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(mesh_->mass, k); it; ++it)
      y.segment<2>(2 * it.row()) += f * it.value() * x.segment<2>(2 * it.col());
  return y;
}

void DeformableGrain::start_step(double h, double theta)
{
  h_     = h;
  theta_ = theta;
  u_n_   = u;
  v_n_   = v;
}

void DeformableGrain::step_forces(const Vec2 &gravity)
{
  if (gravity.isZero(0.))
    f_ext_ = Eigen::VectorXd::Zero(n_dofs()); // M 0, exactly
  else
    {
      Eigen::VectorXd g(n_dofs());
      for (unsigned a = 0; a < mesh_->n_nodes(); ++a)
        g.segment<2>(2 * a) = gravity;
      f_ext_ = mass_times(g); // consistent body force: int rho N_a g dV = sum_b M_ab g
    }
  rhs_n_ = mass_times(v_n_);
  if (theta_ < 1.)
    {
      Eigen::VectorXd f;
      evaluate(u_n_, &f, nullptr, nullptr);
      rhs_n_ += h_ * (1. - theta_) * (f_ext_ - f);
    }
}

Eigen::VectorXd DeformableGrain::displacement_for(const Eigen::VectorXd &vel) const
{
  return u_n_ + h_ * ((1. - theta_) * v_n_ + theta_ * vel);
}

Eigen::VectorXd DeformableGrain::newton_free_velocity(const Eigen::VectorXd &vk)
{
  // R(v) = M (v - v_n) - h (1-theta) F_n - h theta F(u(v)), F = f_ext - f_int;
  // dR/dv = M + h^2 theta^2 K_t.
  const Eigen::VectorXd f = factorise(displacement_for(vk));
  const Eigen::VectorXd R = mass_times(vk) - rhs_n_ - h_ * theta_ * (f_ext_ - f);
  return vk - solve(R);
}

Eigen::VectorXd DeformableGrain::factorise(const Eigen::VectorXd &uk)
{
  drop_iteration_matrix(); // the factorisation is replaced (or left broken by a throw)
  Qk_     = Mat2::Identity();
  turned_ = false;
  last_u_ = uk;
  Eigen::VectorXd       f;
  const double          c = h_ * h_ * theta_ * theta_, mf = density_ * scale_ * scale_;
  Evaluation            ev;
  if (factorisation_ == Factorisation::dense)
    {
      ev = evaluate(uk, &f, &K_dense_, nullptr);
      if (!ev.inverted)
        {
          K_dense_ *= c;
          for (int k = 0; k < mesh_->mass.outerSize(); ++k)
            for (Eigen::SparseMatrix<double>::InnerIterator it(mesh_->mass, k); it; ++it)
              for (unsigned i = 0; i < 2; ++i)
                K_dense_(2 * it.row() + i, 2 * it.col() + i) += mf * it.value();
          // K^ must be positive definite for W = H K^-1 H^T to be a compliance: if the
          // tangent's negative part outweighs M / (h theta)^2 (high pressure, strongly
          // distorted iterate), the step is cut, which raises M relative to h^2 K_t.
          llt_.compute(K_dense_);
          for (double alpha = 1.; llt_.info() != Eigen::Success; alpha *= 4.)
            {
              if (alpha > max_shift_)
                throw_indefinite(uk);
              // Modified iteration matrix K^ + alpha M (the added part is (alpha - previous) M).
              const double add = (alpha == 1. ? 1. : 0.75 * alpha) * mf;
              for (int k = 0; k < mesh_->mass.outerSize(); ++k)
                for (Eigen::SparseMatrix<double>::InnerIterator it(mesh_->mass, k); it; ++it)
                  for (unsigned i = 0; i < 2; ++i)
                    K_dense_(2 * it.row() + i, 2 * it.col() + i) += add * it.value();
              llt_.compute(K_dense_);
              ++shifted_;
            }
        }
    }
  else if (factorisation_ == Factorisation::mumps)
    {
      // All processes: each assembles the tangent of its cells; MUMPS factorises K^ on all.
      std::shared_ptr<DistributedFactorisation> &part = *mumps_;
      if (!part)
        {
          const unsigned                      nv = mesh_->element == MeshTemplate::Element::p1 ? 3 : 4;
          std::vector<std::vector<unsigned>> dofs(mesh_->cells.size());
          for (std::size_t c = 0; c < dofs.size(); ++c)
            for (unsigned a = 0; a < nv; ++a)
              dofs[c].push_back(2 * mesh_->cells[c][a]), dofs[c].push_back(2 * mesh_->cells[c][a] + 1);
          part = std::make_shared<DistributedFactorisation>(mesh_->pattern, dofs);
        }
      std::vector<double> values;
      ev = mesh_->element == MeshTemplate::Element::p1 ? evaluate_cells<3, 1>(uk, &f, nullptr, &values, part.get()) :
                                                          evaluate_cells<4, 4>(uk, &f, nullptr, &values, part.get());
      if (!ev.inverted) // every process saw every cell's J: they agree
        {
          for (double &x : values)
            x *= c;
          double              mass_coef = mf;
          std::vector<double> mass(values.size());
          auto                factorise_with = [&] {
            for (std::size_t k = 0; k < mass.size(); ++k)
              mass[k] = mass_coef * mesh_->pattern_mass[k];
            return part->factorise(values, mass);
          };
          for (double alpha = 1.; !factorise_with(); alpha *= 4.)
            {
              if (alpha > max_shift_)
                throw_indefinite(uk);
              mass_coef += (alpha == 1. ? 1. : 0.75 * alpha) * mf;
              ++shifted_;
            }
        }
    }
  else
    {
      std::vector<double> values;
      ev = evaluate(uk, &f, nullptr, &values);
      if (!ev.inverted)
        {
          if (K_sparse_.nonZeros() == 0)
            K_sparse_ = mesh_->pattern;
          double *val = K_sparse_.valuePtr();
          for (std::size_t k = 0; k < values.size(); ++k)
            val[k] = c * values[k] + mf * mesh_->pattern_mass[k];
          if (!*pattern_done_)
            {
              sparse_ldlt_->analyzePattern(K_sparse_);
              *pattern_done_ = true;
            }
          sparse_ldlt_->factorize(K_sparse_);
          auto spd = [&] {
            return sparse_ldlt_->info() == Eigen::Success && (sparse_ldlt_->vectorD().array() > 0.).all();
          };
          for (double alpha = 1.; !spd(); alpha *= 4.)
            {
              if (alpha > max_shift_)
                throw_indefinite(uk);
              const double add = (alpha == 1. ? 1. : 0.75 * alpha) * mf;
              for (std::size_t k = 0; k < values.size(); ++k)
                val[k] += add * mesh_->pattern_mass[k];
              sparse_ldlt_->factorize(K_sparse_);
              ++shifted_;
            }
        }
    }
  if (ev.inverted)
    throw NumericalError("grain " + std::to_string(id_) + ": inverted element (J <= 0)");
  return f;
}

void DeformableGrain::throw_indefinite(const Eigen::VectorXd &uk) const
{
  throw IndefiniteIterationMatrix("grain " + std::to_string(id_) + ": M + h^2 theta^2 K_t is not positive definite" +
                                    (std::getenv("SOFTGRAINS_DEBUG_CUTS") ? " " + describe_indefinite(uk) : ""),
                                  id_);
}

std::string DeformableGrain::describe_indefinite(const Eigen::VectorXd &uk) const
{
  // Debug aid (SOFTGRAINS_DEBUG_CUTS): the most negative mode of K_t against M.
  const MeshTemplate &m = *mesh_;
  Eigen::MatrixXd K, Kiso, M = Eigen::MatrixXd::Zero(n_dofs(), n_dofs());
  evaluate(uk, nullptr, &K, nullptr);
  DeformableGrain iso(*this);
  iso.law_.kappa = 0.;
  iso.evaluate(uk, nullptr, &Kiso, nullptr);
  const double mf = density_ * scale_ * scale_;
  for (int k = 0; k < m.mass.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m.mass, k); it; ++it)
      for (unsigned i = 0; i < 2; ++i)
        M(2 * it.row() + i, 2 * it.col() + i) += mf * it.value();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  const Eigen::VectorXd phi = es.eigenvectors().col(0).normalized();
  const double          c   = h_ * h_ * theta_ * theta_;
  char                  buf[512];
  std::string           s;
  std::snprintf(buf, sizeof buf, "h^2 lambda_min = %.3g (next %.3g %.3g), iso part %.3g, vol part %.3g;", c * es.eigenvalues()(0),
                c * es.eigenvalues()(1), c * es.eigenvalues()(2), c * phi.dot(Kiso * phi), c * phi.dot((K - Kiso) * phi));
  s += buf;
  // cells by modal amplitude
  std::vector<std::pair<double, unsigned>> amp;
  for (unsigned cc = 0; cc < m.cells.size(); ++cc)
    {
      double a2 = 0.;
      for (unsigned k = 0; k < m.nodes_per_cell(); ++k)
        a2 += phi.segment<2>(2 * m.cells[cc][k]).squaredNorm();
      amp.push_back({a2, cc});
    }
  std::sort(amp.rbegin(), amp.rend());
  DeformableGrain at(*this);
  at.u = uk;
  const std::vector<double> Jt = at.cell_dilatation();
  for (unsigned r = 0; r < 4; ++r)
    {
      const unsigned cc = amp[r].second;
      const auto    &nd = m.cells[cc];
      const bool     q1 = m.nodes_per_cell() == 4; // hourglass: the Q1 pattern + - - + (0 for a triangle)
      const double   hx = q1 ? phi(2 * nd[0]) - phi(2 * nd[1]) - phi(2 * nd[2]) + phi(2 * nd[3]) : 0.;
      const double   hy = q1 ? phi(2 * nd[0] + 1) - phi(2 * nd[1] + 1) - phi(2 * nd[2] + 1) + phi(2 * nd[3] + 1) : 0.;
      int            nb = 0;
      for (unsigned k = 0; k < m.nodes_per_cell(); ++k)
        nb += m.boundary_slot[nd[k]] >= 0;
      std::snprintf(buf, sizeof buf, " cell %u: amp %.2f, hourglass %.2f, J~ %.5f, p/mu %.3f, %d boundary nodes;", cc,
                    amp[r].first, (hx * hx + hy * hy) / (4. * amp[r].first), Jt[cc],
                    law_.kappa * NeoHookean::dU(Jt[cc]) / law_.mu, nb);
      s += buf;
    }
  return s;
}

Eigen::VectorXd DeformableGrain::chord_free_velocity(const Eigen::VectorXd &vk) const
{
  Eigen::VectorXd  f;
  const Evaluation ev = evaluate(displacement_for(vk), &f, nullptr, nullptr);
  if (ev.inverted)
    throw NumericalError("grain " + std::to_string(id_) + ": inverted element (J <= 0)");
  const Eigen::VectorXd R = mass_times(vk) - rhs_n_ - h_ * theta_ * (f_ext_ - f);
  return vk - solve(R);
}

bool DeformableGrain::iteration_matrix_positive_definite(double h, double theta) const
{
  DeformableGrain probe(*this); // the grain's own factorisation and kept matrix stay as they are
  probe.begin_step(h, theta, Vec2::Zero());
  try
    {
      probe.factorise(probe.displacement_for(probe.v));
      return true;
    }
  catch (const NumericalError &)
    {
      return false;
    }
}

DeformableGrain::KeptMatrix DeformableGrain::kept_matrix() const
{
  return {*matrix_h_, theta_, last_u_};
}

void DeformableGrain::restore_kept_matrix(const KeptMatrix &k)
{
  if (!(k.h > 0.))
    return drop_iteration_matrix();
  // The step under way (begin_step) keeps its h and theta: a grain moved to another process
  // mid-step (MoreauJean) gets its kept matrix at the step's start.
  const double h = h_, theta = theta_;
  h_     = k.h;
  theta_ = k.theta;
  factorise(k.u); // the same numbers as when it was kept: assembly and factorisation are deterministic
  keep_iteration_matrix();
  h_ = h, theta_ = theta;
}

void DeformableGrain::keep_iteration_matrix()
{
  const auto    &bnd = mesh_->boundary;
  Eigen::MatrixXd E  = Eigen::MatrixXd::Zero(n_dofs(), 2 * bnd.size());
  for (unsigned s = 0; s < bnd.size(); ++s)
    E(2 * bnd[s], 2 * s) = E(2 * bnd[s] + 1, 2 * s + 1) = 1.;
  Cb_            = solve_many(E);
  *matrix_h_     = h_;
  kept_rotation_ = rotation(last_u_);
}

void DeformableGrain::orient_kept_matrix(const Eigen::VectorXd &uu)
{
  const double a = rotation(uu) - kept_rotation_;
  Qk_ << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  turned_ = a != 0.;
}

Eigen::MatrixXd DeformableGrain::turn(const Eigen::MatrixXd &x, const Mat2 &A)
{
  Eigen::MatrixXd y(x.rows(), x.cols());
  for (Eigen::Index a = 0; a < x.rows(); a += 2)
    y.middleRows<2>(a).noalias() = A * x.middleRows<2>(a);
  return y;
}

double DeformableGrain::rotation(const Eigen::VectorXd &uu) const
{
  Vec2 X0 = Vec2::Zero(), x0 = Vec2::Zero();
  for (unsigned a : mesh_->boundary)
    X0 += reference(a), x0 += reference(a) + uu.segment<2>(2 * a);
  X0 /= mesh_->boundary.size(), x0 /= mesh_->boundary.size();
  double c = 0., s = 0.;
  for (unsigned a : mesh_->boundary)
    {
      const Vec2 X = reference(a) - X0, x = reference(a) + uu.segment<2>(2 * a) - x0;
      c += X.dot(x), s += cross(X, x);
    }
  return std::atan2(s, c);
}

Eigen::VectorXd DeformableGrain::solve(const Eigen::VectorXd &x) const
{
  auto raw = [&](const Eigen::VectorXd &y) -> Eigen::VectorXd {
    if (factorisation_ == Factorisation::sparse)
      return sparse_ldlt_->solve(y);
    if (factorisation_ == Factorisation::mumps)
      return (*mumps_)->solve(y);
    return llt_.solve(y);
  };
  if (!turned_)
    return raw(x);
  return turn(raw(turn(x, Qk_.transpose())), Qk_); // (Q~ K^ Q~^T)^-1 x = Q~ K^-1 Q~^T x
}

Eigen::MatrixXd DeformableGrain::solve_many(const Eigen::MatrixXd &X) const
{
  if (turned_)
    return turn(raw_solve(turn(X, Qk_.transpose())), Qk_);
  return raw_solve(X);
}

Eigen::MatrixXd DeformableGrain::inverse_block(const std::vector<unsigned> &dofs) const
{
  Eigen::MatrixXd B;
  if (factorisation_ == Factorisation::mumps)
    B = (*mumps_)->inverse_block(dofs);
  else
    {
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(n_dofs(), Eigen::Index(dofs.size()));
      for (std::size_t i = 0; i < dofs.size(); ++i)
        E(dofs[i], Eigen::Index(i)) = 1.;
      const Eigen::MatrixXd full = raw_solve(E);
      B.resize(E.cols(), E.cols());
      for (std::size_t i = 0; i < dofs.size(); ++i)
        B.row(Eigen::Index(i)) = full.row(dofs[i]);
    }
  if (!turned_)
    return B;
  // (Q~ K^ Q~^T)^-1 = Q~ K^-1 Q~^T, restricted to whole nodes: turn the rows, then the columns.
  const Eigen::MatrixXd rows_turned = turn(B, Qk_);
  return turn(rows_turned.transpose(), Qk_).transpose();
}

Eigen::MatrixXd DeformableGrain::raw_solve(const Eigen::MatrixXd &X) const
{
  if (factorisation_ == Factorisation::sparse)
    return sparse_ldlt_->solve(X);
  if (factorisation_ == Factorisation::mumps)
    return (*mumps_)->solve_many(X);
  return llt_.solve(X);
}

void DeformableGrain::end_step(const Eigen::VectorXd &vel)
{
  u = displacement_for(vel);
  v = vel;
}

void DeformableGrain::restore_step()
{
  u = u_n_;
  v = v_n_;
}
} // namespace softgrains
