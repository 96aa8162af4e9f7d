#pragma once
/// The communication range of chapter 5 (Assumption 5.4): a relay and an
/// explorer hear each other while ‖P(x_e − x_r)‖ <= R_com, with P picking the
/// planar components (x, y) of each agent's state. A membership region over
/// the two agents' joint state, as region.hpp describes.
///
/// Joint-state layout. The region's state is the stacked vector
/// x = [x_r; x_e] of dimension n_r + n_e <= kMaxStateDim: the relay's block
/// first (components 0 .. n_r − 1), the explorer's block after it
/// (n_r .. n_r + n_e − 1). Within each block the config names which components
/// hold x and y (for the §5.5 relay (x, y, yaw) and explorer (x, y, θ): 0 and 1
/// in both blocks, i.e. components 0, 1 and 3, 4 of the joint state).
/// StackJointState writes that vector from the two agents' states; the world
/// does it with the true states to ask the region (sensor, crossing search).
/// A supervisor never sees the joint state.
///
/// Witness w(x) = ‖P_e x_e − P_r x_r‖ − R_com: the signed distance of the
/// planar separation to the range, negative while they hear each other.
/// WitnessLipschitz() = √2 with respect to the joint state: |Δw| <=
/// ‖P_e Δx_e − P_r Δx_r‖ <= ‖P_e Δx_e‖ + ‖P_r Δx_r‖ <= √2 ‖Δx‖ (Cauchy–Schwarz
/// on the two block norms), with equality for Δx_e = −Δx_r along the separation.
///
/// Reading of the text (docs/FIDELITY.md): Assumption 5.4 and §5.4.2 write the
/// range as ‖x_e − x_r‖ <= R_com over the whole state (x, y, yaw), a norm that
/// adds metres and radians; a radio's range is planar, so only (x, y) enter.
///
/// Not shaped: nothing plans a return into a joint-state region by its
/// geometry (the relay plans toward the explorer's estimate, §5.4.3). Not for
/// an occluded or anisotropic radio, nor for a range with a latency (the world
/// models dropout and latency of the link, not the region).

#include <string>

#include "dwell/math/vector.hpp"
#include "dwell/regions/region.hpp"

namespace dwell::regions {

/// The two blocks of the joint state and R_com. Lengths in metres.
struct CommunicationRangeConfig {
  int relay_dim = 3;     ///< n_r: the relay's state (x, y, yaw) of §5.4.1
  int explorer_dim = 3;  ///< n_e: the explorer's pose (x, y, θ) of (5-47)
  int relay_x = 0, relay_y = 1;        ///< planar components within the relay's block
  int explorer_x = 0, explorer_y = 1;  ///< planar components within the explorer's block
  double range_m = 0.6;  ///< R_com > 0 (§5.5: 0.6 m)

  /// Throws dwell::InvalidParameter naming the field, its value and the rule.
  void Validate() const;
  /// Validate() as a bool; the message in *error (may be null).
  bool IsValid(std::string* error) const;
};

class CommunicationRangeRegion final : public Region {
 public:
  /// @throws dwell::InvalidParameter (a std::invalid_argument), one line, e.g.
  ///   "CommunicationRangeRegion: range_m = 0 is invalid; expected a finite number > 0".
  explicit CommunicationRangeRegion(const CommunicationRangeConfig& config);

  /// n_r + n_e.
  int dim() const override { return config_.relay_dim + config_.explorer_dim; }
  /// ‖P_e x_e − P_r x_r‖ − R_com on the joint state x = [x_r; x_e]. Allocation-free, never throws.
  double Witness(const Vec& x) const override;
  /// √2 (header comment).
  double WitnessLipschitz() const override;
  /// e.g. "communication range R_com = 0.6 m between relay (x, y) = components [0, 1] and explorer
  /// (x, y) = components [3, 4] of the joint state [x_r (3); x_e (3)]".
  std::string Describe() const override;

  /// ‖P_e x_e − P_r x_r‖ from the two agents' own states (dims n_r, n_e): the
  /// planar separation the relay measures at contact (§5.5). Allocation-free.
  double PlanarDistance(const Vec& x_r, const Vec& x_e) const;
  /// joint = [x_r; x_e] (dims n_r, n_e; joint resized to dim() within its
  /// fixed capacity). Allocation-free.
  void StackJointState(const Vec& x_r, const Vec& x_e, Vec& joint) const;
  const CommunicationRangeConfig& config() const { return config_; }

 private:
  CommunicationRangeConfig config_;
};

}  // namespace dwell::regions
