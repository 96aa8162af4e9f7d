// The bounded disturbance d(t) of (3-1) (disturbance.hpp): every kind stays
// inside the bounds it reports (NormBound = sup ‖d‖₂, ComponentBound =
// sup ‖d‖_∞), and those bounds are tight (the sample maxima come close);
// the stream is a pure function of the seed, held piecewise constant over
// period_s, independent of how often At() is called; `scale` multiplies.
//
// Statistics: N independent draws. "Tight" checks use events whose chance of
// failing is astronomically small (stated beside each); no tolerance is a
// fudge: each is derived in a comment.

#include "dwell/sim/disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>
#include "../support/test_helpers.hpp"

namespace dwell::sim {
namespace {

using dwell::testing::MakeVec;

constexpr int kDraws = 20000;
constexpr double kRoundoff = 1e-15;  // relative slack for ‖·‖ of values at the bound

DisturbanceConfig Uniform() {  // §3.6: each component from U[0, 0.06]
  DisturbanceConfig c;
  c.kind = DisturbanceKind::kUniform;
  c.low = MakeVec({0.0, 0.0, 0.0});
  c.high = MakeVec({0.06, 0.06, 0.06});
  c.period_s = 1.0;
  return c;
}
DisturbanceConfig UniformSigned() {
  DisturbanceConfig c = Uniform();
  c.low = MakeVec({-0.05, -0.02, 0.01});
  c.high = MakeVec({0.03, 0.04, 0.02});
  return c;
}
DisturbanceConfig TruncatedNormal() {
  DisturbanceConfig c;
  c.kind = DisturbanceKind::kTruncatedNormal;
  c.mean = MakeVec({0.01, -0.02, 0.0});
  c.sigma = 0.02;
  c.bound = 0.03;
  c.period_s = 1.0;
  return c;
}
DisturbanceConfig NormBounded() {  // §4.6: ‖d‖ <= 0.05
  DisturbanceConfig c;
  c.kind = DisturbanceKind::kNormBounded;
  c.bound = 0.05;
  c.period_s = 1.0;
  return c;
}

/// kDraws successive draws (one per hold interval).
std::vector<Vec> Draws(const DisturbanceConfig& config, int dim, std::uint64_t seed, int count = kDraws) {
  Disturbance d(config, dim, seed);
  std::vector<Vec> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) out.push_back(d.At(static_cast<double>(k) * config.period_s));
  return out;
}

// ---------------------------------------------------------------------------
// Bounds

TEST(DisturbanceBounds, ReportedBoundsMatchTheirDefinitions) {
  // uniform [0, 0.06]^3: ‖d‖₂ <= 0.06 √3, ‖d‖_∞ <= 0.06.
  EXPECT_NEAR(Disturbance(Uniform(), 3, 1).NormBound(), 0.06 * std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(Disturbance(Uniform(), 3, 1).ComponentBound(), 0.06, 1e-15);
  // signed box: per component max(|low|, |high|) = 0.05, 0.04, 0.02.
  EXPECT_NEAR(Disturbance(UniformSigned(), 3, 1).NormBound(), std::sqrt(0.05 * 0.05 + 0.04 * 0.04 + 0.02 * 0.02), 1e-15);
  EXPECT_NEAR(Disturbance(UniformSigned(), 3, 1).ComponentBound(), 0.05, 1e-15);
  // truncated normal: |mean_i| + bound = 0.04, 0.05, 0.03.
  EXPECT_NEAR(Disturbance(TruncatedNormal(), 3, 1).NormBound(), std::sqrt(0.04 * 0.04 + 0.05 * 0.05 + 0.03 * 0.03),
              1e-15);
  EXPECT_NEAR(Disturbance(TruncatedNormal(), 3, 1).ComponentBound(), 0.05, 1e-15);
  // norm-bounded: both are the radius.
  EXPECT_EQ(Disturbance(NormBounded(), 3, 1).NormBound(), 0.05);
  EXPECT_EQ(Disturbance(NormBounded(), 3, 1).ComponentBound(), 0.05);
  // none.
  DisturbanceConfig none;
  none.period_s = 0.01;
  EXPECT_EQ(Disturbance(none, 3, 1).NormBound(), 0.0);
  EXPECT_EQ(Disturbance(none, 3, 1).ComponentBound(), 0.0);
}

TEST(DisturbanceBounds, EveryKindStaysWithinItsBoundsOverManyDraws) {
  struct Case {
    const char* name;
    DisturbanceConfig config;
  };
  for (const Case& c : {Case{"uniform", Uniform()}, Case{"uniform signed", UniformSigned()},
                        Case{"truncated normal", TruncatedNormal()}, Case{"norm bounded", NormBounded()}}) {
    SCOPED_TRACE(c.name);
    for (double scale : {1.0, 2.5}) {
      SCOPED_TRACE(scale);
      DisturbanceConfig config = c.config;
      config.scale = scale;
      const Disturbance reference(config, 3, 7);
      const double norm_bound = reference.NormBound(), component_bound = reference.ComponentBound();
      double max_norm = 0.0, max_component = 0.0;
      for (const Vec& d : Draws(config, 3, 7)) {
        ASSERT_EQ(d.size(), 3);
        ASSERT_TRUE(d.allFinite());
        max_norm = std::max(max_norm, d.norm());
        max_component = std::max(max_component, d.cwiseAbs().maxCoeff());
        // The kind's own support, component by component.
        for (int i = 0; i < 3; ++i) {
          if (config.kind == DisturbanceKind::kUniform) {
            ASSERT_GE(d[i], scale * config.low[i]);
            ASSERT_LE(d[i], scale * config.high[i]);
          } else if (config.kind == DisturbanceKind::kTruncatedNormal) {
            ASSERT_LE(std::abs(d[i] - scale * config.mean[i]), scale * config.bound * (1.0 + kRoundoff));
          }
        }
      }
      EXPECT_LE(max_norm, norm_bound * (1.0 + kRoundoff));
      EXPECT_LE(max_component, component_bound * (1.0 + kRoundoff));
      // Tight: the bounds are attained in the limit, so the sample maxima
      // come close. Chance that this fails for a correct implementation:
      //   norm bounded, ‖d‖ < 0.99 b in all draws: (0.99³)^N ≈ e^-603;
      //   uniform [0, .06]: every d_i < 0.95 · 0.06: 0.95^N ≈ e^-1026;
      //   signed box, d_0 > −0.0475 always: (0.0775/0.08)^N ≈ e^-635;
      //   truncated normal, component 1 (mean −0.02, half-width 1.5σ) never
      //   below −0.0475 (z < −1.375): (1 − 0.0205)^N ≈ e^-414.
      if (config.kind == DisturbanceKind::kNormBounded) {
        EXPECT_GT(max_norm, 0.99 * norm_bound);
      } else {
        EXPECT_GT(max_component, 0.95 * component_bound);
      }
    }
  }
}

TEST(DisturbanceBounds, NormBoundedIsUniformInTheBall) {
  // Uniform in the 3-ball of radius b: P(‖d‖ <= b/2) = 1/8. Over N draws the
  // count has standard deviation sqrt(N p (1-p)) = 46.8; 5σ = 234 draws
  // (1.2% of N) is the tolerance on the fraction.
  int inner = 0;
  double sum[3] = {0, 0, 0};
  for (const Vec& d : Draws(NormBounded(), 3, 11)) {
    if (d.norm() <= 0.025) ++inner;
    for (int i = 0; i < 3; ++i) sum[i] += d[i];
  }
  const double fraction = static_cast<double>(inner) / kDraws;
  EXPECT_NEAR(fraction, 0.125, 5.0 * std::sqrt(0.125 * 0.875 / kDraws));
  // Zero mean: each component has variance b²/5 (uniform ball, n = 3), so the
  // mean of N has σ = b/sqrt(5N) = 1.6e-4; 5σ tolerance.
  for (double s : sum) EXPECT_NEAR(s / kDraws, 0.0, 5.0 * 0.05 / std::sqrt(5.0 * kDraws));
}

TEST(DisturbanceBounds, UniformHasTheMeanOfItsBox) {
  // Each component of U[0, 0.06] has mean 0.03 and σ = 0.06/√12; the mean of
  // N draws has σ = 0.06/sqrt(12 N) = 1.2e-4; 5σ tolerance.
  double sum[3] = {0, 0, 0};
  for (const Vec& d : Draws(Uniform(), 3, 13)) {
    for (int i = 0; i < 3; ++i) sum[i] += d[i];
  }
  for (double s : sum) EXPECT_NEAR(s / kDraws, 0.03, 5.0 * 0.06 / std::sqrt(12.0 * kDraws));
}

TEST(DisturbanceBounds, NoneIsZero) {
  DisturbanceConfig none;
  none.period_s = 0.01;
  Disturbance d(none, 3, 5);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(d.At(0.01 * k), Vec::Zero(3));
}

// ---------------------------------------------------------------------------
// Seeds, holding, scale

TEST(DisturbanceStream, SameSeedSameSequenceDifferentSeedDiffers) {
  for (const DisturbanceConfig& config : {Uniform(), TruncatedNormal(), NormBounded()}) {
    const std::vector<Vec> a = Draws(config, 3, 42, 500), b = Draws(config, 3, 42, 500), c = Draws(config, 3, 43, 500);
    int differing = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k], b[k]) << "draw " << k;  // bit for bit
      if (a[k] != c[k]) ++differing;
    }
    EXPECT_EQ(differing, 500);  // continuous distributions: no equal draw between streams
  }
}

TEST(DisturbanceStream, HeldConstantOverEachPeriodAndRedrawnAtItsEnd) {
  // The simulator's use: ticks of 10 ms, a hold of 50 ms (5 ticks). The value
  // changes exactly at the ticks k = 0 mod 5 (the 1e-9 guard in At absorbs
  // the rounding of k·0.01/0.05) and nowhere else.
  DisturbanceConfig config = NormBounded();
  config.period_s = 0.05;
  Disturbance d(config, 3, 3);
  Vec previous = d.At(0.0);
  int changes = 0;
  for (int k = 1; k <= 1000; ++k) {
    const Vec now = d.At(0.01 * k);
    if (k % 5 == 0) {
      EXPECT_NE(now, previous) << "tick " << k;
      ++changes;
    } else {
      EXPECT_EQ(now, previous) << "tick " << k;
    }
    previous = now;
  }
  EXPECT_EQ(changes, 200);
}

TEST(DisturbanceStream, ValueInsideAnIntervalIsItsStartValue) {
  DisturbanceConfig config = Uniform();
  config.period_s = 0.3;
  Disturbance d(config, 3, 9);
  for (int k = 0; k < 50; ++k) {
    const double start = 0.3 * k;
    const Vec at_start = d.At(start);
    EXPECT_EQ(d.At(start + 0.1), at_start);
    EXPECT_EQ(d.At(start + 0.2999), at_start);
  }
}

TEST(DisturbanceStream, IndependentOfHowOftenAtIsCalledInsideAnInterval) {
  // Stream A: one call per hold interval. Stream B, same seed: 17 calls per
  // interval at scattered instants. Stream C: only every third interval.
  // Each interval's value is the same in all three (draws are made in the
  // order of the intervals, whatever the calls).
  DisturbanceConfig config = TruncatedNormal();
  config.period_s = 0.1;
  Disturbance a(config, 3, 21), b(config, 3, 21), c(config, 3, 21);
  for (int k = 0; k < 300; ++k) {
    const double start = 0.1 * k;
    const Vec va = a.At(start + 0.05);
    for (int j = 0; j < 17; ++j) {
      const Vec vb = b.At(start + 0.1 * j / 17.0);
      EXPECT_EQ(vb, va) << "interval " << k << ", call " << j;
    }
    if (k % 3 == 0) {
      EXPECT_EQ(c.At(start + 0.07), va) << "interval " << k;
    }
  }
}

TEST(DisturbanceStream, ScaleMultipliesEveryDrawAndTheBounds) {
  for (const DisturbanceConfig& base : {Uniform(), TruncatedNormal(), NormBounded()}) {
    DisturbanceConfig scaled = base;
    scaled.scale = 3.0;
    const std::vector<Vec> one = Draws(base, 3, 5, 1000), three = Draws(scaled, 3, 5, 1000);
    for (std::size_t k = 0; k < one.size(); ++k) EXPECT_EQ(three[k], 3.0 * one[k]) << "draw " << k;
    EXPECT_NEAR(Disturbance(scaled, 3, 5).NormBound(), 3.0 * Disturbance(base, 3, 5).NormBound(), 1e-15);
    EXPECT_NEAR(Disturbance(scaled, 3, 5).ComponentBound(), 3.0 * Disturbance(base, 3, 5).ComponentBound(), 1e-15);
  }
  DisturbanceConfig zero = NormBounded();
  zero.scale = 0.0;
  for (const Vec& d : Draws(zero, 3, 5, 100)) EXPECT_EQ(d, Vec::Zero(3));
}

// ---------------------------------------------------------------------------
// Validation and names

TEST(DisturbanceValidate, NamesTheOffendingField) {
  const auto expect_error = [](DisturbanceConfig config, int dim, const std::string& field) {
    const std::string error = config.Validate(dim);
    EXPECT_NE(error.find(field), std::string::npos) << "'" << error << "' should name " << field;
    EXPECT_EQ(error.find('\n'), std::string::npos);
    EXPECT_THROW(Disturbance(config, dim, 1), std::invalid_argument);
  };
  for (const DisturbanceConfig& ok : {Uniform(), UniformSigned(), TruncatedNormal(), NormBounded()}) {
    EXPECT_EQ(ok.Validate(3), "");
  }
  DisturbanceConfig c = NormBounded();
  c.period_s = 0.0;
  expect_error(c, 3, "period_s");
  c.period_s = std::nan("");
  expect_error(c, 3, "period_s");
  c.period_s = std::numeric_limits<double>::infinity();
  expect_error(c, 3, "period_s");
  c = NormBounded();
  c.scale = -1.0;
  expect_error(c, 3, "scale");
  c = NormBounded();
  c.bound = -0.1;
  expect_error(c, 3, "bound");
  c = Uniform();
  expect_error(c, 2, "low and high");  // 3 components for a 2-D state
  c.high = MakeVec({0.06, 0.06});
  expect_error(c, 3, "low and high");
  c = Uniform();
  c.low[1] = 0.07;  // low > high
  expect_error(c, 3, "low[1]");
  c = TruncatedNormal();
  c.sigma = 0.0;
  expect_error(c, 3, "sigma");
  c = TruncatedNormal();
  c.bound = 0.0;
  expect_error(c, 3, "bound");
  c = TruncatedNormal();
  c.mean = MakeVec({0.0, 0.0});
  expect_error(c, 3, "mean");
  c.mean = Vec();  // empty mean = 0 is allowed
  EXPECT_EQ(c.Validate(3), "");
  const Disturbance zero_mean(c, 3, 1);
  EXPECT_NEAR(zero_mean.ComponentBound(), 0.03, 1e-15);
}

TEST(DisturbanceKindNames, RoundTripAndRejectUnknown) {
  for (DisturbanceKind kind : {DisturbanceKind::kNone, DisturbanceKind::kUniform, DisturbanceKind::kTruncatedNormal,
                               DisturbanceKind::kNormBounded}) {
    EXPECT_EQ(ParseDisturbanceKind(ToString(kind)), kind);
  }
  EXPECT_EQ(ToString(DisturbanceKind::kTruncatedNormal), "truncated_normal");
  const std::string message =
      dwell::testing::MessageOf<std::invalid_argument>([] { ParseDisturbanceKind("gaussian"); }).second;
  EXPECT_NE(message.find("gaussian"), std::string::npos) << message;
}

}  // namespace
}  // namespace dwell::sim
