#pragma once
/// A design's fresh state, made in one place: MakeStateOf<State>(design) is
/// a new State, Reset at t0 = 0 with the estimate x̂ = 0 (dim n), which is what
/// Design::MakeState promises (supervisor/design.hpp). A design whose state
/// is a DesignState of its own whose Reset sets every field writes
///
///   std::unique_ptr<DesignState> MakeState() const override { return MakeStateOf<MyState>(*this); }
///
/// Not for a design whose Reset lives elsewhere (the holonomic designs reset
/// through their estimation part), nor in per-tick code: it allocates.

#include <memory>

#include "dwell/math/vector.hpp"
#include "dwell/supervisor/design.hpp"

namespace dwell::supervisor {

/// A new State (derived from DesignState) of `design`, Reset at t0 = 0 with x̂ = 0 (dim design.dim()).
template <class State, class D>
std::unique_ptr<DesignState> MakeStateOf(const D& design) {
  auto state = std::make_unique<State>();
  design.Reset(0.0, Vec::Zero(design.dim()), *state);
  return state;
}

}  // namespace dwell::supervisor
