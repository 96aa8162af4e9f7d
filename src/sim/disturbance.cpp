#include "dwell/sim/disturbance.hpp"

#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace dwell::sim {

DisturbanceKind ParseDisturbanceKind(const std::string& name) {
  if (name == "none") return DisturbanceKind::kNone;
  if (name == "uniform") return DisturbanceKind::kUniform;
  if (name == "truncated_normal") return DisturbanceKind::kTruncatedNormal;
  if (name == "norm_bounded") return DisturbanceKind::kNormBounded;
  throw std::invalid_argument(
      fmt::format("disturbance kind '{}' is unknown; expected none, uniform, truncated_normal or norm_bounded", name));
}

std::string ToString(DisturbanceKind kind) {
  switch (kind) {
    case DisturbanceKind::kNone: return "none";
    case DisturbanceKind::kUniform: return "uniform";
    case DisturbanceKind::kTruncatedNormal: return "truncated_normal";
    case DisturbanceKind::kNormBounded: return "norm_bounded";
  }
  return "?";
}

std::string DisturbanceConfig::Validate(int dim) const {
  if (!(period_s > 0.0) || !std::isfinite(period_s)) return fmt::format("period_s = {}; expected > 0", period_s);
  if (!(scale >= 0.0) || !std::isfinite(scale)) return fmt::format("scale = {}; expected >= 0", scale);
  switch (kind) {
    case DisturbanceKind::kNone: return {};
    case DisturbanceKind::kUniform:
      if (low.size() != dim || high.size() != dim) {
        return fmt::format("low and high need {} components (got {} and {})", dim, low.size(), high.size());
      }
      for (int i = 0; i < dim; ++i) {
        if (!(low[i] <= high[i])) return fmt::format("low[{}] = {} > high[{}] = {}; expected low <= high", i, low[i], i, high[i]);
      }
      return {};
    case DisturbanceKind::kTruncatedNormal:
      if (!(sigma > 0.0)) return fmt::format("sigma = {}; expected > 0", sigma);
      if (!(bound > 0.0)) return fmt::format("bound = {}; expected > 0", bound);
      if (mean.size() != 0 && mean.size() != dim) return fmt::format("mean needs {} components (got {})", dim, mean.size());
      return {};
    case DisturbanceKind::kNormBounded:
      if (!(bound >= 0.0)) return fmt::format("bound = {}; expected >= 0", bound);
      return {};
  }
  return "unknown kind";
}

Disturbance::Disturbance(const DisturbanceConfig& config, int dim, std::uint64_t seed, AgentIndex agent)
    : config_(config), dim_(dim), rng_(StreamSeed(seed, Stream::kDisturbance, agent)), value_(Vec::Zero(dim)) {
  if (auto error = config.Validate(dim); !error.empty()) throw std::invalid_argument("disturbance: " + error);
  if (config_.kind == DisturbanceKind::kTruncatedNormal && config_.mean.size() == 0) config_.mean = Vec::Zero(dim);
}

void Disturbance::Draw() {
  switch (config_.kind) {
    case DisturbanceKind::kNone: value_.setZero(); break;
    case DisturbanceKind::kUniform:
      for (int i = 0; i < dim_; ++i) {
        value_[i] = boost::random::uniform_real_distribution<double>(config_.low[i], config_.high[i])(rng_);
      }
      break;
    case DisturbanceKind::kTruncatedNormal:
      for (int i = 0; i < dim_; ++i) {
        boost::random::normal_distribution<double> normal(0.0, config_.sigma);
        double sample = normal(rng_);
        while (std::abs(sample) > config_.bound) sample = normal(rng_);  // rejection: exact truncation
        value_[i] = config_.mean[i] + sample;
      }
      break;
    case DisturbanceKind::kNormBounded: {
      // Uniform in the ball: Gaussian direction, radius bound · U^{1/n}.
      boost::random::normal_distribution<double> normal(0.0, 1.0);
      double norm = 0.0;
      do {
        for (int i = 0; i < dim_; ++i) value_[i] = normal(rng_);
        norm = value_.norm();
      } while (norm == 0.0);
      const double u = boost::random::uniform_real_distribution<double>(0.0, 1.0)(rng_);
      value_ *= config_.bound * std::pow(u, 1.0 / dim_) / norm;
      break;
    }
  }
  if (config_.scale != 1.0) value_ *= config_.scale;  // x · 1 = x: skipping it changes no bit
}

const Vec& Disturbance::At(double t) {
  if (t < hold_until_s_) return value_;  // the common case, without the division below
  const auto interval = static_cast<std::int64_t>(std::floor(t / config_.period_s + 1e-9));
  while (interval_ < interval) {
    Draw();
    ++interval_;
  }
  // floor(t / period + 1e-9) stays interval_ for every t below this (1e-6 of a period of slack).
  hold_until_s_ = (static_cast<double>(interval_ + 1) - 1e-6) * config_.period_s;
  return value_;
}

double Disturbance::NormBound() const {
  switch (config_.kind) {
    case DisturbanceKind::kNone: return 0.0;
    case DisturbanceKind::kUniform: {
      double sq = 0.0;
      for (int i = 0; i < dim_; ++i) {
        const double m = std::max(std::abs(config_.low[i]), std::abs(config_.high[i]));
        sq += m * m;
      }
      return config_.scale * std::sqrt(sq);
    }
    case DisturbanceKind::kTruncatedNormal: {
      double sq = 0.0;
      for (int i = 0; i < dim_; ++i) {
        const double m = std::abs(config_.mean[i]) + config_.bound;
        sq += m * m;
      }
      return config_.scale * std::sqrt(sq);
    }
    case DisturbanceKind::kNormBounded: return config_.scale * config_.bound;
  }
  return 0.0;
}

double Disturbance::ComponentBound() const {
  switch (config_.kind) {
    case DisturbanceKind::kNone: return 0.0;
    case DisturbanceKind::kUniform: {
      double m = 0.0;
      for (int i = 0; i < dim_; ++i) m = std::max({m, std::abs(config_.low[i]), std::abs(config_.high[i])});
      return config_.scale * m;
    }
    case DisturbanceKind::kTruncatedNormal: return config_.scale * (config_.mean.cwiseAbs().maxCoeff() + config_.bound);
    case DisturbanceKind::kNormBounded: return config_.scale * config_.bound;
  }
  return 0.0;
}

}  // namespace dwell::sim
