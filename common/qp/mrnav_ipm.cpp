// Project-owned sparse primal-dual interior point method (Mehrotra predictor-corrector).
//
// Problem (after Ruiz equilibration and cost scaling):
//   min 0.5 x'Hx + c'x  s.t.  E x = b,  lo <= C x <= hi,
// where E holds the equality rows (and fixed variables) and C the inequality rows followed by
// the bounded variables (unit rows). Every finite side of C gets a slack s > 0 and a multiplier
// z > 0. Each Newton system is reduced to the quasi-definite system
//   [ H + C'WC + rho I   E'       ] [dx]   [ -r_d + C'q ]
//   [ E                 -delta I  ] [-dy] = [ -r_e       ],   W = Z_l/S_l + Z_u/S_u,
// factorised by a sparse LDL' with an AMD ordering computed once per solve. Inequality rows
// with identical column patterns (every sample of one Bezier piece) are stored as dense blocks,
// so C'WC is assembled with dense rank updates and C x with dense products.

#include "qp/backends.hpp"

#include <Eigen/Dense>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace mrnav::qp::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Iteration cap when SolverSettings::max_iterations is 0.
constexpr int kDefaultMaxIterations = 100;
// Ruiz equilibration passes over [H A'; A 0].
constexpr int kRuizPasses = 4;
// Static primal and dual regularisation of the reduced KKT matrix (scaled units), corrected by
// iterative refinement. A larger primal value stalls the dual residual of LP-like problems, whose
// reduced matrix is nearly singular along directions no active constraint controls.
constexpr double kPrimalRegularisation = 1e-12;
constexpr double kDualRegularisation = 1e-9;
// The complementarity gap is held 100x tighter than the residuals: the distance of the iterate
// from an active bound is roughly gap / multiplier, and small multipliers are common.
constexpr double kGapFactor = 1e-2;
// Rows whose weight z/s is below this fraction of the smallest Hessian diagonal entry of their
// columns are left out of the reduced KKT matrix (their right-hand side terms are kept).
constexpr double kDropWeight = 1e-6;
// Multiple of |H||x| (entrywise) below which the dual residual counts as converged: the rounding
// error of evaluating Hx when its terms cancel, ~eps |H||x| per product, grown by the scaling and
// the ~40 terms of a row; 1000 eps (2.2e-13) from the DREAM QPs of docs/qp.md "Ill-conditioning".
constexpr double kDualRoundingFloor = 1000.0 * std::numeric_limits<double>::epsilon();
// Iterative refinement steps of a corrector direction.
constexpr int kMaxRefinements = 2;
// Relative KKT residual below which a direction is not refined further.
constexpr double kRefinementTolerance = 1e-10;
// Fraction of the step to the boundary of the positive orthant.
constexpr double kStepFraction = 0.995;
// Scaled dual norm above which the iterates are tested for a Farkas certificate.
constexpr double kCertificateDualNorm = 1e6;
// Largest stationarity error ||E'y + C'(zl - zu)|| of an accepted certificate and smallest support
// value, both in scaled units for multipliers normalised to unit infinity norm. The two are
// separate absolute tests: a stationarity error relative to the support lets large bounds
// (support ~1e5) turn far-from-stationary multipliers into a certificate.
constexpr double kCertificateTolerance = 1e-6;

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using DenseRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
// The KKT matrix is stored as the upper triangle in AMD order, so the factorisation reads it in
// place instead of permuting a copy at every iteration.
using Ldlt = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper, Eigen::NaturalOrdering<int>>;

// Inequality rows sharing one column pattern, stored densely.
struct RowGroup {
  std::vector<int> cols;
  std::vector<int> items;  // indices into the inequality item arrays
  DenseRows block;         // items x cols, scaled
  std::vector<int> kpos;   // K value index of (cols[a], cols[b]) for a >= b, column-major a + k b
  double drop_weight{0.0}; // rows with a weight at or below this are left out of C'WC
  DenseRows weighted;      // scratch: sqrt(w) .* rows of block that are kept
  MatrixX gram;            // scratch: block' W block
  VectorX xg;              // scratch: gathered x
  VectorX vg;              // scratch: gathered item values
};

class IpmSolver final : public Solver {
 public:
  explicit IpmSolver(const SolverSettings& settings) : Solver(settings) {}

 private:
  Result doSolve(const Problem& problem, const core::StopCondition& stop) const override;
};

// All data of one solve in scaled space.
class Ipm {
 public:
  Ipm(const Problem& problem, const SolverSettings& settings) : p_(problem), settings_(settings) {}

  Result run(const core::StopCondition& stop);

 private:
  void classify();
  void equilibrate();
  void buildScaled();
  void buildKktPattern();
  [[nodiscard]] bool factorise(const VectorX& w);
  void solveKkt(const VectorX& rhs, VectorX& sol, int max_refinements);

  void applyC(const VectorX& x, VectorX& out);
  void applyCt(const VectorX& v, VectorX& out);
  void computeResiduals();
  void newtonDirection(const VectorX& rcl, const VectorX& rcu, int max_refinements);
  [[nodiscard]] double maxStep() const;
  [[nodiscard]] bool infeasibilityCertificate(std::string& detail);
  [[nodiscard]] bool unboundedCertificate(std::string& detail);
  [[nodiscard]] VectorX unscaledX() const { return d_.cwiseProduct(x_); }

  const Problem& p_;
  const SolverSettings& settings_;
  int n_{0};
  RowMatrix a_rows_;  // p_.constraints, row-major

  // Row classification (original indices).
  std::vector<int> eq_rows_;     // equality rows of p_.constraints
  std::vector<int> fixed_vars_;  // variables with var_lower == var_upper
  std::vector<int> in_rows_;     // inequality rows with at least one finite side
  std::vector<int> bvars_;       // variables with a finite, non-equal bound
  std::string trivial_infeasible_;

  // Scaling: x = D x_scaled, row r scaled by e_[r], objective by cost_scale_.
  VectorX d_;
  VectorX e_;
  double cost_scale_{1.0};

  // Scaled data.
  SparseMatrix h_;  // full symmetric
  SparseMatrix h_abs_;  // |h_| entrywise: the dual residual's rounding floor
  VectorX c_;
  RowMatrix eq_;    // (equality rows; fixed variables) x n
  VectorX b_;
  std::vector<RowGroup> groups_;
  int mi_{0};       // inequality rows
  int items_{0};    // inequality rows + bounded variables
  VectorX lo_, hi_;          // finite bounds of the items (0 where absent)
  VectorX has_lo_, has_hi_;  // 1 where the side is finite, else 0
  VectorX item_unscale_;  // multiplies an item residual to get original constraint units

  // Reduced KKT system.
  SparseMatrix k_;
  VectorX k_base_;
  VectorX k_reg_;
  std::vector<int> diag_pos_;
  Eigen::VectorXi perm_;  // new index of every unpermuted KKT index
  Ldlt ldlt_;
  double rho_{kPrimalRegularisation};
  double delta_{kDualRegularisation};

  // Iterates and residuals.
  VectorX x_, y_, sl_, su_, zl_, zu_;
  VectorX r_, rpl_, rpu_, rd_, re_;
  VectorX dx_, dy_, dsl_, dsu_, dzl_, dzu_;
  VectorX w_, rhs_, sol_, residual_, rhs_perm_, sol_perm_, tmp_n_, tmp_items_, ct_nu_, et_y_, hx_, hx_abs_;
  int sides_{0};
};

void Ipm::classify() {
  n_ = p_.numVariables();
  const int m = p_.numConstraints();
  a_rows_ = p_.constraints;
  const RowMatrix& a = a_rows_;
  for (int r = 0; r < m; ++r) {
    const double lo = p_.lower[r];
    const double hi = p_.upper[r];
    if (!std::isfinite(lo) && !std::isfinite(hi)) {
      continue;
    }
    bool empty = true;
    for (RowMatrix::InnerIterator it(a, r); it; ++it) {
      empty = empty && it.value() == 0.0;
    }
    if (empty) {
      if (lo > 0.0 || hi < 0.0) {
        std::ostringstream out;
        out << "row " << r << " has no coefficients but bounds [" << lo << ", " << hi << "]";
        trivial_infeasible_ = out.str();
      }
      continue;
    }
    (lo == hi ? eq_rows_ : in_rows_).push_back(r);
  }
  for (int j = 0; j < n_; ++j) {
    const double lo = p_.var_lower[j];
    const double hi = p_.var_upper[j];
    if (lo == hi) {
      fixed_vars_.push_back(j);
    } else if (std::isfinite(lo) || std::isfinite(hi)) {
      bvars_.push_back(j);
    }
  }
}

void Ipm::equilibrate() {
  // Ruiz: alternately divide every column of [H A'; A 0] and every row of A by the square root
  // of its infinity norm (rows of fixed variables are unit rows and follow their column).
  d_ = VectorX::Ones(n_);
  const int m = p_.numConstraints();
  e_ = VectorX::Ones(m);
  const SparseMatrix& h = p_.hessian;
  VectorX col_norm(n_);
  VectorX row_norm(m);
  for (int pass = 0; pass < kRuizPasses; ++pass) {
    for (int j = 0; j < n_; ++j) {
      double norm = 0.0;
      for (SparseMatrix::InnerIterator it(h, j); it; ++it) {
        norm = std::max(norm, std::abs(it.value()) * d_[it.row()]);
      }
      col_norm[j] = norm * d_[j];
    }
    row_norm.setZero();
    for (const std::vector<int>* rows : {&eq_rows_, &in_rows_}) {
      for (int r : *rows) {
        double norm = 0.0;
        for (RowMatrix::InnerIterator it(a_rows_, r); it; ++it) {
          const double v = std::abs(it.value()) * d_[it.col()] * e_[r];
          norm = std::max(norm, v);
          col_norm[it.col()] = std::max(col_norm[it.col()], v);
        }
        row_norm[r] = norm;
      }
    }
    for (int j = 0; j < n_; ++j) {
      if (col_norm[j] > 0.0) {
        d_[j] /= std::sqrt(std::clamp(col_norm[j], 1e-8, 1e8));
      }
    }
    for (int r = 0; r < m; ++r) {
      if (row_norm[r] > 0.0) {
        e_[r] /= std::sqrt(std::clamp(row_norm[r], 1e-8, 1e8));
      }
    }
  }
}

void Ipm::buildScaled() {
  const VectorX& d = d_;
  h_ = p_.hessian;
  for (int j = 0; j < n_; ++j) {
    for (SparseMatrix::InnerIterator it(h_, j); it; ++it) {
      it.valueRef() *= d[it.row()] * d[j];
    }
  }
  c_ = d.cwiseProduct(p_.linear);
  // Cost scaling: bring the mean column norm of H and the linear term to about one.
  double mean_col = 0.0;
  for (int j = 0; j < n_; ++j) {
    double col = 0.0;
    for (SparseMatrix::InnerIterator it(h_, j); it; ++it) {
      col = std::max(col, std::abs(it.value()));
    }
    mean_col += col;
  }
  mean_col /= n_;
  const double cost_norm = std::max(mean_col, c_.lpNorm<Eigen::Infinity>());
  cost_scale_ = cost_norm > 0.0 ? std::clamp(1.0 / cost_norm, 1e-4, 1e4) : 1.0;
  h_ *= cost_scale_;
  c_ *= cost_scale_;
  h_abs_ = h_.cwiseAbs();

  const RowMatrix& a = a_rows_;
  // Equality rows followed by fixed variables.
  const int me = static_cast<int>(eq_rows_.size() + fixed_vars_.size());
  std::vector<Eigen::Triplet<double, int>> eq_triplets;
  b_.resize(me);
  for (std::size_t k = 0; k < eq_rows_.size(); ++k) {
    const int r = eq_rows_[k];
    for (RowMatrix::InnerIterator it(a, r); it; ++it) {
      eq_triplets.emplace_back(static_cast<int>(k), it.col(), it.value() * e_[r] * d[it.col()]);
    }
    b_[static_cast<Eigen::Index>(k)] = p_.lower[r] * e_[r];
  }
  for (std::size_t k = 0; k < fixed_vars_.size(); ++k) {
    const int j = fixed_vars_[k];
    const auto row = static_cast<int>(eq_rows_.size() + k);
    eq_triplets.emplace_back(row, j, 1.0);
    b_[row] = p_.var_lower[j] / d[j];
  }
  eq_.resize(me, n_);
  eq_.setFromTriplets(eq_triplets.begin(), eq_triplets.end());
  eq_.makeCompressed();

  // Inequality items: rows (grouped by pattern) then bounded variables.
  mi_ = static_cast<int>(in_rows_.size());
  items_ = mi_ + static_cast<int>(bvars_.size());
  lo_.resize(items_);
  hi_.resize(items_);
  item_unscale_.resize(items_);
  std::map<std::vector<int>, int> pattern_group;
  std::vector<int> pattern;
  for (int k = 0; k < mi_; ++k) {
    const int r = in_rows_[static_cast<std::size_t>(k)];
    pattern.clear();
    for (RowMatrix::InnerIterator it(a, r); it; ++it) {
      pattern.push_back(it.col());
    }
    auto found = pattern_group.find(pattern);
    if (found == pattern_group.end()) {
      found = pattern_group.emplace(pattern, static_cast<int>(groups_.size())).first;
      groups_.emplace_back();
      groups_.back().cols = pattern;
    }
    groups_[static_cast<std::size_t>(found->second)].items.push_back(k);
    lo_[k] = p_.lower[r] * e_[r];
    hi_[k] = p_.upper[r] * e_[r];
    item_unscale_[k] = 1.0 / e_[r];
  }
  for (RowGroup& g : groups_) {
    const auto rows = static_cast<Eigen::Index>(g.items.size());
    const auto cols = static_cast<Eigen::Index>(g.cols.size());
    g.block.resize(rows, cols);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const int r = in_rows_[static_cast<std::size_t>(g.items[static_cast<std::size_t>(i)])];
      Eigen::Index c = 0;
      for (RowMatrix::InnerIterator it(a, r); it; ++it, ++c) {
        g.block(i, c) = it.value() * e_[r] * d[it.col()];
      }
    }
    double min_diag = kInf;
    for (int j : g.cols) {
      min_diag = std::min(min_diag, std::max(h_.coeff(j, j), 0.0));
    }
    g.drop_weight = kDropWeight * min_diag;
    g.weighted.resize(rows, cols);
    g.gram.resize(cols, cols);
    g.xg.resize(cols);
    g.vg.resize(rows);
  }
  for (std::size_t k = 0; k < bvars_.size(); ++k) {
    const int j = bvars_[k];
    const int item = mi_ + static_cast<int>(k);
    lo_[item] = p_.var_lower[j] / d[j];
    hi_[item] = p_.var_upper[j] / d[j];
    item_unscale_[item] = d[j];
  }
  has_lo_.resize(items_);
  has_hi_.resize(items_);
  sides_ = 0;
  for (int k = 0; k < items_; ++k) {
    has_lo_[k] = std::isfinite(lo_[k]) ? 1.0 : 0.0;
    has_hi_[k] = std::isfinite(hi_[k]) ? 1.0 : 0.0;
    if (has_lo_[k] == 0.0) {
      lo_[k] = 0.0;
    }
    if (has_hi_[k] == 0.0) {
      hi_[k] = 0.0;
    }
    sides_ += static_cast<int>(has_lo_[k] + has_hi_[k]);
  }
}

void Ipm::buildKktPattern() {
  const int me = static_cast<int>(eq_.rows());
  const int nk = n_ + me;
  std::vector<Eigen::Triplet<double, int>> t;
  for (int j = 0; j < nk; ++j) {
    t.emplace_back(j, j, 0.0);
  }
  for (int j = 0; j < n_; ++j) {
    for (SparseMatrix::InnerIterator it(h_, j); it; ++it) {
      if (it.row() > j) {
        t.emplace_back(it.row(), j, 0.0);
      }
    }
  }
  for (const RowGroup& g : groups_) {
    for (int a : g.cols) {
      for (int b : g.cols) {
        if (a > b) {
          t.emplace_back(a, b, 0.0);
        }
      }
    }
  }
  for (int r = 0; r < me; ++r) {
    for (RowMatrix::InnerIterator it(eq_, r); it; ++it) {
      t.emplace_back(n_ + r, it.col(), 0.0);
    }
  }
  SparseMatrix lower(nk, nk);
  lower.setFromTriplets(t.begin(), t.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(lower, inverse);
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> forward = inverse.inverse();
  perm_ = forward.indices();
  for (auto& triplet : t) {
    const int a = perm_[triplet.row()];
    const int b = perm_[triplet.col()];
    triplet = Eigen::Triplet<double, int>(std::min(a, b), std::max(a, b), 0.0);
  }
  k_.resize(nk, nk);
  k_.setFromTriplets(t.begin(), t.end());
  k_.makeCompressed();

  // Value index of the entry (row, col) of the unpermuted matrix.
  const auto position = [this](int row, int col) {
    const int a = perm_[row];
    const int b = perm_[col];
    const int r = std::min(a, b);
    const int c = std::max(a, b);
    const int* begin = k_.innerIndexPtr() + k_.outerIndexPtr()[c];
    const int* end = k_.innerIndexPtr() + k_.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(begin, end, r) - k_.innerIndexPtr());
  };
  k_base_ = VectorX::Zero(k_.nonZeros());
  diag_pos_.resize(static_cast<std::size_t>(nk));
  for (int j = 0; j < nk; ++j) {
    diag_pos_[static_cast<std::size_t>(j)] = position(j, j);
  }
  for (int j = 0; j < n_; ++j) {
    for (SparseMatrix::InnerIterator it(h_, j); it; ++it) {
      if (it.row() >= j) {
        k_base_[position(static_cast<int>(it.row()), j)] += it.value();
      }
    }
  }
  for (int r = 0; r < me; ++r) {
    for (RowMatrix::InnerIterator it(eq_, r); it; ++it) {
      k_base_[position(n_ + r, static_cast<int>(it.col()))] += it.value();
    }
  }
  for (RowGroup& g : groups_) {
    const auto k = g.cols.size();
    g.kpos.assign(k * k, -1);
    for (std::size_t b = 0; b < k; ++b) {
      for (std::size_t a = b; a < k; ++a) {
        const int ra = std::max(g.cols[a], g.cols[b]);
        const int cb = std::min(g.cols[a], g.cols[b]);
        g.kpos[a + k * b] = position(ra, cb);
      }
    }
  }
  k_reg_.resize(nk);
  ldlt_.analyzePattern(k_);
}

bool Ipm::factorise(const VectorX& w) {
  const int me = static_cast<int>(eq_.rows());
  for (int attempt = 0; attempt < 8; ++attempt) {
    double* values = k_.valuePtr();
    std::copy(k_base_.data(), k_base_.data() + k_base_.size(), values);
    for (RowGroup& g : groups_) {
      // Rows with a negligible weight (far from their bounds) are left out of C'WC: the matrix
      // changes by less than kDropWeight relative to H, i.e. an inexact Newton step.
      const auto rows = static_cast<Eigen::Index>(g.items.size());
      Eigen::Index kept = 0;
      for (Eigen::Index i = 0; i < rows; ++i) {
        const double wi = w[g.items[static_cast<std::size_t>(i)]];
        if (wi > g.drop_weight) {
          g.weighted.row(kept++) = std::sqrt(wi) * g.block.row(i);
        }
      }
      if (kept == 0) {
        continue;
      }
      g.gram.setZero();
      g.gram.selfadjointView<Eigen::Lower>().rankUpdate(g.weighted.topRows(kept).transpose());
      const auto k = static_cast<Eigen::Index>(g.cols.size());
      for (Eigen::Index b = 0; b < k; ++b) {
        for (Eigen::Index a = b; a < k; ++a) {
          values[g.kpos[static_cast<std::size_t>(a + k * b)]] += g.gram(a, b);
        }
      }
    }
    for (std::size_t k = 0; k < bvars_.size(); ++k) {
      values[diag_pos_[static_cast<std::size_t>(bvars_[k])]] += w[mi_ + static_cast<int>(k)];
    }
    for (int j = 0; j < n_; ++j) {
      values[diag_pos_[static_cast<std::size_t>(j)]] += rho_;
      k_reg_[perm_[j]] = rho_;
    }
    for (int r = 0; r < me; ++r) {
      values[diag_pos_[static_cast<std::size_t>(n_ + r)]] -= delta_;
      k_reg_[perm_[n_ + r]] = -delta_;
    }
    ldlt_.factorize(k_);
    bool ok = ldlt_.info() == Eigen::Success;
    if (ok) {
      // Quasi-definite: the pivots of the primal block are positive and those of the dual
      // block negative; anything else means the regularisation is too small.
      const VectorX& dvec = ldlt_.vectorD();
      int positive = 0;
      for (Eigen::Index i = 0; i < dvec.size(); ++i) {
        if (!std::isfinite(dvec[i]) || dvec[i] == 0.0) {
          ok = false;
          break;
        }
        positive += dvec[i] > 0.0 ? 1 : 0;
      }
      ok = ok && positive == n_;
    }
    if (ok) {
      return true;
    }
    rho_ *= 100.0;
    delta_ *= 100.0;
  }
  return false;
}

void Ipm::solveKkt(const VectorX& rhs, VectorX& sol, int max_refinements) {
  const auto nk = static_cast<Eigen::Index>(perm_.size());
  rhs_perm_.resize(nk);
  for (Eigen::Index i = 0; i < nk; ++i) {
    rhs_perm_[perm_[i]] = rhs[i];
  }
  sol_perm_ = ldlt_.solve(rhs_perm_);
  // Iterative refinement against the unregularised matrix, only while it pays.
  const double rhs_norm = rhs.lpNorm<Eigen::Infinity>();
  for (int step = 0; step < max_refinements; ++step) {
    residual_ = rhs_perm_ - (k_.selfadjointView<Eigen::Upper>() * sol_perm_ - k_reg_.cwiseProduct(sol_perm_));
    if (residual_.lpNorm<Eigen::Infinity>() <= kRefinementTolerance * (1.0 + rhs_norm)) {
      break;
    }
    sol_perm_ += ldlt_.solve(residual_);
  }
  sol.resize(nk);
  for (Eigen::Index i = 0; i < nk; ++i) {
    sol[i] = sol_perm_[perm_[i]];
  }
}

void Ipm::applyC(const VectorX& x, VectorX& out) {
  out.resize(items_);
  for (RowGroup& g : groups_) {
    for (std::size_t a = 0; a < g.cols.size(); ++a) {
      g.xg[static_cast<Eigen::Index>(a)] = x[g.cols[a]];
    }
    g.vg.noalias() = g.block * g.xg;
    for (std::size_t i = 0; i < g.items.size(); ++i) {
      out[g.items[i]] = g.vg[static_cast<Eigen::Index>(i)];
    }
  }
  for (std::size_t k = 0; k < bvars_.size(); ++k) {
    out[mi_ + static_cast<int>(k)] = x[bvars_[k]];
  }
}

void Ipm::applyCt(const VectorX& v, VectorX& out) {
  out.setZero(n_);
  for (RowGroup& g : groups_) {
    for (std::size_t i = 0; i < g.items.size(); ++i) {
      g.vg[static_cast<Eigen::Index>(i)] = v[g.items[i]];
    }
    g.xg.noalias() = g.block.transpose() * g.vg;
    for (std::size_t a = 0; a < g.cols.size(); ++a) {
      out[g.cols[a]] += g.xg[static_cast<Eigen::Index>(a)];
    }
  }
  for (std::size_t k = 0; k < bvars_.size(); ++k) {
    out[bvars_[k]] += v[mi_ + static_cast<int>(k)];
  }
}

void Ipm::computeResiduals() {
  applyC(x_, r_);
  rpl_ = has_lo_.cwiseProduct(r_ - lo_ - sl_);
  rpu_ = has_hi_.cwiseProduct(hi_ - r_ - su_);
  applyCt(zl_ - zu_, ct_nu_);
  et_y_.noalias() = eq_.transpose() * y_;
  hx_.noalias() = h_ * x_;
  hx_abs_.noalias() = h_abs_ * x_.cwiseAbs();
  rd_ = hx_ + c_ - et_y_ - ct_nu_;
  re_.noalias() = eq_ * x_;
  re_ -= b_;
}

void Ipm::newtonDirection(const VectorX& rcl, const VectorX& rcu, int max_refinements) {
  // q = -(rcl + zl rpl)/sl (lower sides) + (rcu + zu rpu)/su (upper sides).
  tmp_items_ = has_hi_.cwiseProduct((rcu + zu_.cwiseProduct(rpu_)).cwiseQuotient(su_)) -
               has_lo_.cwiseProduct((rcl + zl_.cwiseProduct(rpl_)).cwiseQuotient(sl_));
  applyCt(tmp_items_, tmp_n_);
  const auto me = eq_.rows();
  rhs_.resize(n_ + me);
  rhs_.head(n_) = tmp_n_ - rd_;
  rhs_.tail(me) = -re_;
  solveKkt(rhs_, sol_, max_refinements);
  dx_ = sol_.head(n_);
  dy_ = -sol_.tail(me);
  applyC(dx_, tmp_items_);
  dsl_ = has_lo_.cwiseProduct(tmp_items_ + rpl_);
  dsu_ = has_hi_.cwiseProduct(rpu_ - tmp_items_);
  dzl_ = has_lo_.cwiseProduct((-rcl - zl_.cwiseProduct(dsl_)).cwiseQuotient(sl_));
  dzu_ = has_hi_.cwiseProduct((-rcu - zu_.cwiseProduct(dsu_)).cwiseQuotient(su_));
}

double Ipm::maxStep() const {
  // Largest alpha <= 1 keeping s + alpha ds and z + alpha dz non-negative (vectorised select).
  const auto limit = [](const VectorX& v, const VectorX& dv) {
    return (dv.array() < 0.0).select(-v.array() / dv.array(), 1.0).minCoeff();
  };
  return std::min({1.0, limit(sl_, dsl_), limit(su_, dsu_), limit(zl_, dzl_), limit(zu_, dzu_)});
}

bool Ipm::infeasibilityCertificate(std::string& detail) {
  // Farkas: E'y + C'(zl - zu) = 0 with zl, zu >= 0 and b'y + lo'zl - hi'zu > 0 proves that no x
  // satisfies the constraints. The diverging multipliers of an infeasible problem approach
  // such a direction; it is accepted when, after normalising the multipliers, the stationarity
  // error is at most kCertificateTolerance and the support at least kCertificateTolerance.
  const double norm = std::max({zl_.lpNorm<Eigen::Infinity>(), zu_.lpNorm<Eigen::Infinity>(),
                                y_.lpNorm<Eigen::Infinity>()});
  if (norm < kCertificateDualNorm) {
    return false;
  }
  const double stationarity = (et_y_ + ct_nu_).lpNorm<Eigen::Infinity>() / norm;
  const double support = (b_.dot(y_) + lo_.dot(has_lo_.cwiseProduct(zl_)) - hi_.dot(has_hi_.cwiseProduct(zu_))) / norm;
  if (support > kCertificateTolerance && stationarity <= kCertificateTolerance) {
    std::ostringstream out;
    out << "Farkas certificate: normalised support " << support << ", stationarity " << stationarity;
    detail = out.str();
    return true;
  }
  return false;
}

bool Ipm::unboundedCertificate(std::string& detail) {
  // A recession direction d (H d = 0, E d = 0, C d inside the recession cone of the bounds)
  // with c'd < 0; the primal iterates of an unbounded problem run away along it.
  const double norm = x_.lpNorm<Eigen::Infinity>();
  if (norm < kCertificateDualNorm) {
    return false;
  }
  const VectorX dir = x_ / norm;
  const double descent = c_.dot(dir);
  if (descent >= -1e-6) {
    return false;
  }
  const double curvature = (h_ * dir).lpNorm<Eigen::Infinity>();
  const double eq = eq_.rows() > 0 ? (eq_ * dir).lpNorm<Eigen::Infinity>() : 0.0;
  VectorX cd;
  applyC(dir, cd);
  double cone = 0.0;
  for (int k = 0; k < items_; ++k) {
    if (has_lo_[k] > 0.0) {
      cone = std::max(cone, -cd[k]);
    }
    if (has_hi_[k] > 0.0) {
      cone = std::max(cone, cd[k]);
    }
  }
  const double tol = 1e-6 * -descent;
  if (curvature <= tol && eq <= tol && cone <= tol) {
    std::ostringstream out;
    out << "recession direction with descent " << descent;
    detail = out.str();
    return true;
  }
  return false;
}

Result Ipm::run(const core::StopCondition& stop) {
  Result result;
  classify();
  if (!trivial_infeasible_.empty()) {
    result.status = Status::kInfeasible;
    result.message = trivial_infeasible_;
    return result;
  }
  equilibrate();
  buildScaled();
  buildKktPattern();

  const auto me = eq_.rows();
  x_ = VectorX::Zero(n_);
  y_ = VectorX::Zero(me);
  sl_ = VectorX::Ones(items_);
  su_ = VectorX::Ones(items_);
  zl_ = VectorX::Zero(items_);
  zu_ = VectorX::Zero(items_);

  // Starting point: minimiser of the objective plus the squared distances of C x to its finite
  // bounds under the equalities, then slacks and multipliers pushed into the interior.
  {
    w_ = has_lo_ + has_hi_;
    if (!factorise(w_)) {
      result.status = Status::kNumericalFailure;
      result.message = "KKT factorisation failed at the starting point";
      return result;
    }
    applyCt(has_lo_.cwiseProduct(lo_) + has_hi_.cwiseProduct(hi_), tmp_n_);
    rhs_.resize(n_ + me);
    rhs_.head(n_) = tmp_n_ - c_;
    rhs_.tail(me) = b_;
    solveKkt(rhs_, sol_, kMaxRefinements);
    x_ = sol_.head(n_);
    y_ = -sol_.tail(me);
    applyC(x_, r_);
    sl_ = r_ - lo_;
    su_ = hi_ - r_;
    double worst = 0.0;
    for (int k = 0; k < items_; ++k) {
      if (has_lo_[k] > 0.0) {
        worst = std::max(worst, -sl_[k]);
      }
      if (has_hi_[k] > 0.0) {
        worst = std::max(worst, -su_[k]);
      }
    }
    const double shift = 1.0 + worst;
    for (int k = 0; k < items_; ++k) {
      sl_[k] = has_lo_[k] > 0.0 ? std::max(sl_[k] + shift, 1.0) : 1.0;
      su_[k] = has_hi_[k] > 0.0 ? std::max(su_[k] + shift, 1.0) : 1.0;
      zl_[k] = has_lo_[k];
      zu_[k] = has_hi_[k];
    }
  }

  const SolverSettings& s = settings_;
  const int max_iterations = s.max_iterations > 0 ? s.max_iterations : kDefaultMaxIterations;
  const double tol = s.tolerance;
  const VectorX primal_unscale_eq = [&] {
    VectorX u(me);
    for (std::size_t k = 0; k < eq_rows_.size(); ++k) {
      u[static_cast<Eigen::Index>(k)] = 1.0 / e_[eq_rows_[k]];
    }
    for (std::size_t k = 0; k < fixed_vars_.size(); ++k) {
      u[static_cast<Eigen::Index>(eq_rows_.size() + k)] = d_[fixed_vars_[k]];
    }
    return u;
  }();
  const VectorX dual_unscale = d_.cwiseInverse() / cost_scale_;
  double bound_scale = 0.0;
  for (int k = 0; k < items_; ++k) {
    bound_scale = std::max({bound_scale, has_lo_[k] * std::abs(lo_[k]) * item_unscale_[k],
                            has_hi_[k] * std::abs(hi_[k]) * item_unscale_[k]});
  }
  bound_scale = std::max(bound_scale, b_.cwiseProduct(primal_unscale_eq).lpNorm<Eigen::Infinity>());
  const double eps_primal = std::min(tol * (1.0 + bound_scale), 0.5 * s.feasibility_tolerance);

  VectorX rcl(items_);
  VectorX rcu(items_);
  for (int iteration = 0;; ++iteration) {
    computeResiduals();
    const double primal = std::max({rpl_.cwiseProduct(item_unscale_).lpNorm<Eigen::Infinity>(),
                                    rpu_.cwiseProduct(item_unscale_).lpNorm<Eigen::Infinity>(),
                                    re_.cwiseProduct(primal_unscale_eq).lpNorm<Eigen::Infinity>()});
    const double dual = rd_.cwiseProduct(dual_unscale).lpNorm<Eigen::Infinity>();
    const double dual_scale =
        std::max({hx_.cwiseProduct(dual_unscale).lpNorm<Eigen::Infinity>(),
                  c_.cwiseProduct(dual_unscale).lpNorm<Eigen::Infinity>(),
                  ct_nu_.cwiseProduct(dual_unscale).lpNorm<Eigen::Infinity>(),
                  et_y_.cwiseProduct(dual_unscale).lpNorm<Eigen::Infinity>()});
    // The rounding floor of the dual residual: Hx is a sum of terms of size |H||x| (entrywise
    // absolute values), which cancel when H has huge entries (DREAM's energy Hessian on short
    // pieces, up to 1e18, docs/qp.md "Ill-conditioning"); no iterate gets below a few machine
    // epsilons of |H||x|, however small |Hx| is.
    const double dual_floor =
        kDualRoundingFloor * hx_abs_.cwiseProduct(dual_unscale).lpNorm<Eigen::Infinity>();
    const double complementarity = has_lo_.cwiseProduct(sl_).dot(zl_) + has_hi_.cwiseProduct(su_).dot(zu_);
    const double objective = (0.5 * x_.dot(hx_) + c_.dot(x_)) / cost_scale_;
    result.iterations = iteration;
    if (primal <= eps_primal && dual <= std::max(tol * (1.0 + dual_scale), dual_floor) &&
        complementarity / cost_scale_ <= kGapFactor * tol * (1.0 + std::abs(objective))) {
      result.status = Status::kOptimal;
      std::ostringstream out;
      out << "converged: primal " << primal << ", dual " << dual << ", complementarity "
          << complementarity / cost_scale_;
      result.message = out.str();
      break;
    }
    if (primal > eps_primal && infeasibilityCertificate(result.message)) {
      result.status = Status::kInfeasible;
      break;
    }
    // A recession direction proves unboundedness only once the iterate is feasible.
    if (primal <= eps_primal && unboundedCertificate(result.message)) {
      result.status = Status::kUnbounded;
      break;
    }
    if (!x_.allFinite() || !std::isfinite(complementarity)) {
      result.status = Status::kNumericalFailure;
      result.message = "iterates became non-finite";
      break;
    }
    if (iteration >= max_iterations) {
      result.status = Status::kIterationLimit;
      std::ostringstream out;
      out << "iteration limit " << max_iterations << ": primal " << primal << ", dual " << dual
          << ", complementarity " << complementarity / cost_scale_;
      result.message = out.str();
      break;
    }
    if (stop.stopRequested()) {
      result.status = Status::kTimeLimit;
      result.message = "stop requested after " + std::to_string(iteration) + " iterations";
      break;
    }

    w_ = has_lo_.cwiseProduct(zl_.cwiseQuotient(sl_)) + has_hi_.cwiseProduct(zu_.cwiseQuotient(su_));
    if (!factorise(w_)) {
      result.status = Status::kNumericalFailure;
      result.message = "KKT factorisation failed at iteration " + std::to_string(iteration);
      break;
    }
    const double mu = sides_ > 0 ? complementarity / sides_ : 0.0;
    // Predictor (affine scaling) direction.
    rcl = has_lo_.cwiseProduct(sl_.cwiseProduct(zl_));
    rcu = has_hi_.cwiseProduct(su_.cwiseProduct(zu_));
    // The predictor only sets the centring parameter: it is not refined.
    newtonDirection(rcl, rcu, 0);
    double alpha = maxStep();
    if (sides_ > 0) {
      const double mu_affine = (has_lo_.cwiseProduct(sl_ + alpha * dsl_).dot(zl_ + alpha * dzl_) +
                                has_hi_.cwiseProduct(su_ + alpha * dsu_).dot(zu_ + alpha * dzu_)) /
                               sides_;
      const double sigma = std::pow(std::clamp(mu_affine / mu, 0.0, 1.0), 3);
      // Corrector: second-order term of the complementarity and the centring target.
      rcl += has_lo_.cwiseProduct(dsl_.cwiseProduct(dzl_) - VectorX::Constant(items_, sigma * mu));
      rcu += has_hi_.cwiseProduct(dsu_.cwiseProduct(dzu_) - VectorX::Constant(items_, sigma * mu));
      newtonDirection(rcl, rcu, kMaxRefinements);
      alpha = std::min(1.0, kStepFraction * maxStep());
    }
    x_ += alpha * dx_;
    y_ += alpha * dy_;
    sl_ += alpha * dsl_;
    su_ += alpha * dsu_;
    zl_ += alpha * dzl_;
    zu_ += alpha * dzu_;
    // Masked sides stay at s = 1, z = 0.
    for (int k = 0; k < items_; ++k) {
      if (has_lo_[k] == 0.0) {
        sl_[k] = 1.0;
        zl_[k] = 0.0;
      }
      if (has_hi_[k] == 0.0) {
        su_[k] = 1.0;
        zu_[k] = 0.0;
      }
    }
  }
  result.solution = unscaledX();
  return result;
}

Result IpmSolver::doSolve(const Problem& problem, const core::StopCondition& stop) const {
  if (stop.stopRequested()) {
    Result result;
    result.status = Status::kTimeLimit;
    result.message = "stop requested before the solve started";
    return result;
  }
  try {
    Ipm ipm(problem, settings());
    return ipm.run(stop);
  } catch (const std::exception& e) {
    Result result;
    result.status = Status::kNumericalFailure;
    result.message = std::string("mrnav_ipm: ") + e.what();
    return result;
  }
}

}  // namespace

std::unique_ptr<Solver> makeMrnavIpmSolver(const SolverSettings& settings) {
  return std::make_unique<IpmSolver>(settings);
}

}  // namespace mrnav::qp::detail
