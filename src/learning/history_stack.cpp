#include "dwell/learning/history_stack.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "dwell/math/validate.hpp"

namespace dwell::learning {
namespace {

constexpr const char* kWhere = "integral concurrent learning history stack (5-29)";

/// A window closes once t − t_open >= Δt, within this relative tolerance (ticks
/// of Δt / k accumulate rounding in t).
constexpr double kWindowTolerance = 1e-9;

/// η / tr C of the replacement rule's Cholesky screen (Insert): C ⪰ 0, so
/// ‖C‖ <= tr C, and the two methods' rounding is a few L ε ‖C‖ < 10⁻¹³ tr C.
constexpr double kScreenMargin = 1e-12;

bool AllFinite(const BasisVec& v) {
  bool finite = true;
  for (Eigen::Index i = 0; i < v.size(); ++i) finite = finite && std::isfinite(v[i]);
  return finite;
}

}  // namespace

const char* ToString(StackEvent event) {
  switch (event) {
    case StackEvent::kNone: return "none";
    case StackEvent::kAdded: return "added";
    case StackEvent::kReplaced: return "replaced";
    case StackEvent::kRejected: return "rejected";
    case StackEvent::kFrozen: return "frozen";
    case StackEvent::kRefused: return "refused";
  }
  return "unknown";
}

HistoryStack::HistoryStack(int basis_size, int state_dim, const HistoryStackConfig& config)
    : basis_size_(basis_size),
      state_dim_(state_dim),
      capacity_(config.capacity),
      window_s_(config.window_s),
      threshold_(config.excitation_threshold) {
  if (basis_size < 2 || basis_size > kMaxBasisSize)
    detail::Fail(kWhere, "basis_size", std::to_string(basis_size), fmt::format("an integer in 2..{}", kMaxBasisSize));
  detail::RequireDimension(kWhere, "state_dim", state_dim);
  if (capacity_ < basis_size || capacity_ > kMaxStackCapacity)
    detail::Fail(kWhere, "capacity", std::to_string(capacity_),
                 fmt::format("an integer in {}..{} (sum Y_l Y_l^T has rank <= capacity, so below L + 1 = {} its "
                             "lambda_min is 0)",
                             basis_size, kMaxStackCapacity, basis_size));
  detail::RequirePositive(kWhere, "window_s", window_s_);
  detail::RequirePositive(kWhere, "excitation_threshold", threshold_);
  // λ_min(A) <= A_ii = Σ_l (∫ tanh)² < N Δt² for a hidden neuron i: above it T never comes.
  const double reachable = static_cast<double>(capacity_) * window_s_ * window_s_;
  if (!(threshold_ < reachable))
    detail::Fail(kWhere, "excitation_threshold", threshold_,
                 fmt::format("< capacity * window_s^2 = {} (lambda_min(sum Y_l Y_l^T) < N dt^2 since |tanh| < 1)",
                             reachable));
}

HistoryStackState HistoryStack::MakeState() const {
  HistoryStackState s;
  s.Y.assign(static_cast<std::size_t>(capacity_), BasisVec::Zero(basis_size_));
  s.b.assign(static_cast<std::size_t>(capacity_), Vec::Zero(state_dim_));
  s.A.setZero(basis_size_, basis_size_);
  s.B.setZero(basis_size_, state_dim_);
  s.window_start_x.setZero(state_dim_);
  s.last_sigma.setZero(basis_size_);
  s.window_Y.setZero(basis_size_);
  s.window_control.setZero(state_dim_);
  return s;
}

double HistoryStack::MinEigenvalue(const GramMat& A) {
  const Eigen::SelfAdjointEigenSolver<GramMat> eig(A, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()[0];  // ascending
}

void HistoryStack::OpenWindow(HistoryStackState& s, double t_s, const Vec& x, const BasisVec& sigma) const {
  s.window_open = true;
  s.window_start_s = t_s;
  s.last_time_s = t_s;
  CopyVec(x, s.window_start_x);
  for (Eigen::Index i = 0; i < basis_size_; ++i) {
    s.last_sigma[i] = sigma[i];
    s.window_Y[i] = 0.0;
  }
  ZeroEntries(state_dim_, s.window_control);
}

StackEvent HistoryStack::Record(HistoryStackState& s, double t_s, const Vec& x, const BasisVec& sigma,
                                bool measured_in_F, const Vec& control_since_last) const {
  if (!measured_in_F) {
    if (s.window_open) {
      s.window_open = false;  // the window saw a tick outside F: discarded
      ++s.windows_discarded;
    }
    return StackEvent::kFrozen;  // the stack is frozen outside F
  }
  const bool sizes_ok = x.size() == state_dim_ && sigma.size() == basis_size_;
  if (!sizes_ok || !std::isfinite(t_s) || !AllFiniteEntries(x) || !AllFinite(sigma)) {
    if (s.window_open) ++s.windows_discarded;
    s.window_open = false;
    return StackEvent::kRefused;
  }
  if (!s.window_open) {
    OpenWindow(s, t_s, x, sigma);
    return StackEvent::kNone;
  }
  const double h = t_s - s.last_time_s;
  if (!(h > 0.0) || control_since_last.size() != state_dim_ || !AllFiniteEntries(control_since_last)) {
    ++s.windows_discarded;
    OpenWindow(s, t_s, x, sigma);  // the interval cannot be integrated: start afresh from this sample
    return StackEvent::kRefused;
  }
  for (Eigen::Index i = 0; i < basis_size_; ++i) {
    s.window_Y[i] += 0.5 * (s.last_sigma[i] + sigma[i]) * h;  // Y_l = ∫σ(x_r)dτ, trapezoid over the tick
    s.last_sigma[i] = sigma[i];
  }
  ForEachEntry(state_dim_, [&](Eigen::Index j) {
    s.window_control[j] += control_since_last[j] * h;  // ∫ v_r dτ, rectangle: exact for the held command
  });
  s.last_time_s = t_s;
  if (!(t_s - s.window_start_s >= window_s_ * (1.0 - kWindowTolerance))) return StackEvent::kNone;

  // The window [t_l − Δt, t_l] closes: b_l = x_r(t_l) − x_r(t_l − Δt) − ∫ v_r dτ (no measured ẋ).
  Vec b(state_dim_);
  ForEachEntry(state_dim_, [&](Eigen::Index j) { b[j] = x[j] - s.window_start_x[j] - s.window_control[j]; });
  BasisVec Y(basis_size_);
  for (Eigen::Index i = 0; i < basis_size_; ++i) Y[i] = s.window_Y[i];
  ++s.windows_closed;
  const StackEvent event = Insert(s, t_s, Y, b);
  OpenWindow(s, t_s, x, sigma);  // back-to-back windows
  return event;
}

StackEvent HistoryStack::Insert(HistoryStackState& s, double t_s, const BasisVec& Y, const Vec& b) const {
  const Eigen::Index p = basis_size_;
  const Eigen::Index n = state_dim_;
  StackEvent event;
  if (s.count < capacity_) {
    const auto l = static_cast<std::size_t>(s.count);
    for (Eigen::Index i = 0; i < p; ++i) s.Y[l][i] = Y[i];
    CopyVec(b, s.b[l]);
    ++s.count;
    for (Eigen::Index c = 0; c < p; ++c) {
      for (Eigen::Index r = 0; r < p; ++r) s.A(r, c) += Y[r] * Y[c];  // A += Y Yᵀ
    }
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index r = 0; r < p; ++r) s.B(r, j) += Y[r] * b[j];  // B += Y bᵀ
    // Weyl: λ_min(A + Y Yᵀ) >= λ_min(A); the eigen solver's rounding (~1e-16 ‖A‖)
    // is not allowed to report a decrease that cannot happen.
    s.lambda_min = std::max(s.lambda_min, MinEigenvalue(s.A));
    event = StackEvent::kAdded;
  } else {
    // Chowdhary & Johnson (2011): try the new window in place of each stored one.
    // A candidate C wins only if λ_min(C) > best. A Cholesky factorisation of
    // C − (best − η) I, a fraction of an eigen-solve's cost, fails only if
    // λ_min(C) <= best − η up to its rounding (a few L ε tr C), and η = 10⁻¹² tr C
    // is far above that and the eigen solver's: such a candidate would have lost
    // to `best` anyway and is skipped. The choice and the stored λ_min are those
    // of solving every candidate.
    GramMat candidate(p, p);
    Eigen::LLT<GramMat> cholesky(p);
    double best = s.lambda_min;
    int best_index = -1;
    for (int l = 0; l < capacity_; ++l) {
      const BasisVec& old = s.Y[static_cast<std::size_t>(l)];
      for (Eigen::Index c = 0; c < p; ++c)
        for (Eigen::Index r = 0; r < p; ++r) candidate(r, c) = s.A(r, c) - old[r] * old[c] + Y[r] * Y[c];
      const double eta = kScreenMargin * candidate.trace();
      cholesky.compute(candidate - (best - eta) * GramMat::Identity(p, p));
      if (cholesky.info() != Eigen::Success) continue;  // λ_min(C) < best: cannot win
      const double lambda = MinEigenvalue(candidate);
      if (lambda > best) {
        best = lambda;
        best_index = l;
      }
    }
    if (best_index < 0) {
      ++s.rejections;
      event = StackEvent::kRejected;
    } else {
      const auto l = static_cast<std::size_t>(best_index);
      const BasisVec& old = s.Y[l];
      for (Eigen::Index c = 0; c < p; ++c)
        for (Eigen::Index r = 0; r < p; ++r) s.A(r, c) = s.A(r, c) - old[r] * old[c] + Y[r] * Y[c];
      for (Eigen::Index j = 0; j < n; ++j)
        for (Eigen::Index r = 0; r < p; ++r) s.B(r, j) = s.B(r, j) - old[r] * s.b[l][j] + Y[r] * b[j];
      for (Eigen::Index i = 0; i < p; ++i) s.Y[l][i] = Y[i];
      CopyVec(b, s.b[l]);
      s.lambda_min = best;  // the λ_min of exactly the A now stored
      ++s.replacements;
      event = StackEvent::kReplaced;
    }
  }
  if (!s.excited && s.lambda_min >= threshold_) {
    s.excited = true;  // T of Assumption 5.6, latched
    s.excitation_time_s = t_s;
  }
  return event;
}

}  // namespace dwell::learning
