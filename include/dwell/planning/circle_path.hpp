#pragma once
/// Circle traversed at a constant angular rate: the desired path of every
/// simulation and experiment in chapters 3 and 4 (§3.6: r = 2 m, π/5 rad/s;
/// §3.7, §4.6: r = 1.5 m, π/15 rad/s; all centred on the feedback region).
///
/// g(t) = c + r [cos φ(t), sin φ(t)] with φ(t) = φ₀ + ω t, ġ = r ω [−sin φ, cos φ].
/// The tangent heading (PlanarEmbedding::heading_component) is φ + π/2 for
/// ω >= 0 and φ − π/2 for ω < 0, with rate ω.

#include <string>

#include "dwell/planning/path.hpp"

namespace dwell::planning {

struct CirclePathOptions {
  double center_x_m = 0.0;
  double center_y_m = 0.0;
  double radius_m = 2.0;                      ///< r > 0 (default §3.6)
  double angular_rate_rad_s = 0.6283185307179586;  ///< ω, any sign (default π/5, §3.6); 0 holds still
  double initial_phase_rad = 0.0;             ///< φ₀: g(0) = c + r [cos φ₀, sin φ₀]
  PlanarEmbedding embedding;

  /// Throws dwell::InvalidParameter naming the field and the rule.
  void Validate() const;
  bool IsValid(std::string* error) const;
};

class CirclePath final : public Path {
 public:
  /// Throws dwell::InvalidParameter on invalid options.
  explicit CirclePath(CirclePathOptions options);
  int dim() const override { return options_.embedding.dim; }
  void Evaluate(double t, Vec& g, Vec& g_dot) const override;
  std::string Describe() const override;
  const CirclePathOptions& options() const { return options_; }

 private:
  CirclePathOptions options_;
};

}  // namespace dwell::planning
