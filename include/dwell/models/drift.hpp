#pragma once
/// The drift f(x, t) of a holonomic agent ẋ = f(x, t) + v + d (3-1).
///
/// An agent's *model* (what its estimator and controller assume) and the
/// *true plant* (what the simulator integrates) are both a Drift; they may
/// differ (the experiments assumed a single integrator for a quadcopter).
/// Implementations are immutable and allocation-free in Evaluate.

#include <functional>
#include <memory>
#include <string>

#include "dwell/math/vector.hpp"

namespace dwell::models {

class Drift {
 public:
  virtual ~Drift() = default;
  /// State dimension n.
  virtual int dim() const = 0;
  /// f(x, t), written into `f` (resized to dim()). x has dim() rows.
  virtual void Evaluate(const Vec& x, double t, Vec& f) const = 0;
  /// A Lipschitz constant c of f in x (the c of (3-19) and (4-9)).
  virtual double LipschitzConstant() const = 0;
  /// True when f does not depend on t. Lets the simulator bound how far a
  /// step can move x from f(x0) and c alone (sim::Plant); false is always safe.
  virtual bool TimeInvariant() const { return false; }
  /// Short description for logs and run metadata, e.g. "linear A = 0.5 I".
  virtual std::string Describe() const = 0;
};

/// f = 0: single integrator ẋ = v + d (Remark 3.1, Remark 4.2).
class ZeroDrift final : public Drift {
 public:
  explicit ZeroDrift(int dim);
  int dim() const override { return dim_; }
  void Evaluate(const Vec& x, double t, Vec& f) const override;
  double LipschitzConstant() const override { return 0.0; }
  bool TimeInvariant() const override { return true; }
  std::string Describe() const override;

 private:
  int dim_;
};

/// f = A x (§3.6 uses A = 0.5 I₃). Lipschitz constant ‖A‖₂.
class LinearDrift final : public Drift {
 public:
  explicit LinearDrift(Mat A);
  int dim() const override { return static_cast<int>(A_.rows()); }
  void Evaluate(const Vec& x, double t, Vec& f) const override;
  double LipschitzConstant() const override { return lipschitz_; }
  bool TimeInvariant() const override { return true; }
  std::string Describe() const override;
  const Mat& A() const { return A_; }

 private:
  Mat A_;
  double lipschitz_;
  bool diagonal_;  ///< A is diagonal: f_i = a_ii x_i (the common case, §3.6), n products instead of n²
  Vec diagonal_entries_;
};

/// A drift supplied by C++ code, with the Lipschitz constant its author vouches for.
class FunctionDrift final : public Drift {
 public:
  using Function = std::function<void(const Vec& x, double t, Vec& f)>;
  FunctionDrift(int dim, Function f, double lipschitz_constant, std::string description);
  int dim() const override { return dim_; }
  void Evaluate(const Vec& x, double t, Vec& f) const override;
  double LipschitzConstant() const override { return lipschitz_; }
  std::string Describe() const override { return description_; }

 private:
  int dim_;
  Function f_;
  double lipschitz_;
  std::string description_;
};

}  // namespace dwell::models
