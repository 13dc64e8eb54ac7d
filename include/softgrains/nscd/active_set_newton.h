#pragma once
// Newton correction of frictionless rigid-contact impulses on their active set, between NLGS
// sweeps (Contact solver/Method = nlgs-newton; docs/design.md, "The contact solver").
#include <softgrains/contact/contact.h>

#include <memory>
#include <vector>

namespace softgrains
{
struct NewtonCorrectionSettings
{
  unsigned interval        = 10;   ///< NLGS sweeps before the first correction and between corrections
  unsigned max_corrections = 8;    ///< per solve
  double   regularisation  = 1e-3; ///< W_AA + eps diag(W_AA): the active Delassus matrix may be singular
};

struct NewtonCorrectionStats
{
  unsigned tried = 0, accepted = 0;
  double   seconds = 0.; ///< assembly, factorisation, solve and line search
};

/// One correction of the frictionless problem  0 <= r  _|_  w = H v + g~ >= 0  (v = v_free + G r),
/// which is the optimality condition of  min_r E(r) = 1/2 r^T W r + q^T r,  r >= 0,  W = H M^-1 H^T.
/// Active set A = {c : r_c - w_c / W_cc > 0} (where the exact local solve would leave the contact
/// closed: a primal-dual active-set guess). The step sets r_I = 0, solves
/// (W_AA + eps D_AA) dr_A = -w_A with a sparse Cholesky factorisation (CHOLMOD, simplicial),
/// projects r onto r >= 0 and keeps the result only if it lowers E (halving the step up to three
/// times), computed exactly as  dE = 1/2 dr^T (w_before + w_after).  A rejected correction leaves
/// r and v as they were. NLGS sweeps follow in every case, so the solution and the convergence
/// test are NLGS's own. v is updated consistently (v += G dr).
class NewtonCorrection
{
public:
  explicit NewtonCorrection(const NewtonCorrectionSettings &s);
  ~NewtonCorrection();
  NewtonCorrection(const NewtonCorrection &) = delete;
  NewtonCorrection &operator=(const NewtonCorrection &) = delete;

  /// Returns true if the correction was accepted.
  bool correct(std::vector<Contact> &contacts, std::vector<Vec3> &v);

  const NewtonCorrectionStats &stats() const { return stats_; }

private:
  struct Impl;
  NewtonCorrectionSettings settings_;
  NewtonCorrectionStats    stats_;
  std::unique_ptr<Impl>    impl_;
};
} // namespace softgrains
