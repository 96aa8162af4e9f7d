// An outside project using the installed dwell: Remark 4.2 with a reset map,
// Section 4.6's reset-map experiment (e_M = 0.9, d_bar = 0.05 -> 18 s).
#include <dwell/theory/dwell_time.hpp>

#include <cstdio>

int main() {
  const double max_dwell = dwell::theory::Rem42MaxLossOfFeedbackDwell(0.05, {0.9, 0.0, 0.0});
  std::printf("max dwell %.2f s\n", max_dwell);
  return max_dwell > 17.99 && max_dwell < 18.01 ? 0 : 1;
}
