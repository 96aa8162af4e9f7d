// Chapter 5's relay scenario sections (design: chapter5-relay): the relay of
// §5.5 flies excursions from F (a disc) to a point on the explorer's path and
// back, learning its unknown drift with a single-layer network and integral
// concurrent learning (5-23)-(5-29), with the budgets of Theorem 5.1, (5-15)
// with (5-46). The true drift is the simulator's: f = Wᵀσ(x) with σ the
// relay's own basis (in its span) plus, for `out_of_span`, a residual the
// basis cannot represent. docs/SCENARIOS.md, "Chapter 5 scenarios", lists the
// keys; the readings behind the choices are in docs/FIDELITY.md, chapter 5.
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "dwell/learning/basis.hpp"
#include "dwell/learning/history_stack.hpp"
#include "dwell/sim/run_output.hpp"
#include "scenario_sections.hpp"

namespace dwell::scenario::detail {
namespace {

constexpr int kRelayDim = 3;  // x_r = (x, y, θ) of §5.5

/// plant.drift: the true drift is a network of the relay's own basis (the only kind).
enum class TrueDriftKind { kNetwork };
constexpr std::array<std::pair<TrueDriftKind, std::string_view>, 1> kTrueDriftNames{{{TrueDriftKind::kNetwork, "network"}}};

/// plant.variant: W in the span of σ, or W plus a residual outside it.
enum class DriftVariant { kInSpan, kOutOfSpan };
constexpr std::array<std::pair<DriftVariant, std::string_view>, 2> kVariantNames{
    {{DriftVariant::kInSpan, "in_span"}, {DriftVariant::kOutOfSpan, "out_of_span"}}};

/// learning.initial_weights: Ŵ(0) = 0, or Ŵ(0) = s W (the simulator's W: "as if learned", or wrong with s != 1).
enum class InitialWeights { kZero, kTruth };
constexpr std::array<std::pair<InitialWeights, std::string_view>, 2> kInitialWeightNames{
    {{InitialWeights::kZero, "zero"}, {InitialWeights::kTruth, "truth"}}};

constexpr std::array<std::pair<supervisor::RelayRatesMode, std::string_view>, 2> kRatesNames{
    {{supervisor::RelayRatesMode::kOnline, "online"}, {supervisor::RelayRatesMode::kPrinted, "printed"}}};

/// The true plant (section `plant`).
struct TruePlant {
  TrueDriftKind drift = TrueDriftKind::kNetwork;
  DriftVariant variant = DriftVariant::kInSpan;
  double weight_norm = 0.015;         ///< ‖W‖_F
  double residual_amplitude = 0.01;   ///< a of the residual a [sin(3y), sin(3x), 0] (out_of_span)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(DWELL_FIELD(drift).Names(kTrueDriftNames).Meaning(
        "f_r = Wᵀσ(x) with σ the relay's own basis (section `learning`); the supervisor never sees W"));
    a->Visit(DWELL_FIELD(variant).Names(kVariantNames).Meaning(
        "`in_span`: f_r = Wᵀσ (ε = 0); `out_of_span`: plus a [sin(3y), sin(3x), 0], ‖ε‖ <= a√2"));
    a->Visit(DWELL_FIELD(weight_norm).Rule("> 0").Meaning(
        "‖W‖_F of the fixed pattern W_i = (cos 1.3i, sin(0.7i + 0.4), 0.3 cos 0.5i), i = 0..L"));
    a->Visit(DWELL_FIELD(residual_amplitude).Rule(">= 0").Meaning("a of the residual (`out_of_span` only)"));
  }
};

/// What section `learning` reads besides Γ (by hand: a matrix).
struct LearningFields {
  int basis_seed = 1;
  InitialWeights initial_weights = InitialWeights::kZero;
  double initial_weights_scale = 1.0;
};

template <class Archive>
void SerializeLearning(Archive& a, supervisor::RelayDesignConfig& c, LearningFields& f) {
  a.In("TanhBasisConfig").Visit(MakeField("neurons", &c.basis.neurons).Rule(">= 1").Meaning(
      "L hidden tanh units (σ ∈ R^{L+1} with the bias unit), at most 32"));
  a.In("TanhBasisConfig").Visit(MakeField("seed", &f.basis_seed).Key("basis_seed").Rule(">= 0").Meaning(
      "seed of A and b (mt19937_64, learning/basis.hpp)"));
  a.In("TanhBasisConfig").Visit(MakeField("input_scale", &c.basis.input_scale).Rule("> 0").Meaning(
      "A_ij ~ U[−s, s) (5-25)"));
  a.In("TanhBasisConfig").Visit(MakeField("bias_scale", &c.basis.bias_scale).Rule(">= 0").Meaning(
      "b_i ~ U[−s, s) (5-25)"));
  a.In("NetworkGains").Visit(MakeField("weight_bound", &c.gains.weight_bound).Rule("> 0").Meaning(
      "W̄ of Assumption 5.7 and of the projection ‖Ŵ‖_F <= W̄ (5-29)"));
  a.In("NetworkGains").Visit(MakeField("concurrent_learning_gain", &c.gains.concurrent_learning_gain).Key("k_cl").Rule(
      ">= 0").Meaning("k_CL of (5-29); 0 switches concurrent learning off"));
  a.In("NetworkGains").Visit(MakeField("projection_margin", &c.gains.projection_margin).Rule("> 0").Meaning(
      "how far past W̄ the projected flow may go"));
  a.In("NetworkGains").Visit(MakeField("substeps", &c.gains.substeps).Rule(">= 1").Meaning(
      "Runge–Kutta 4 steps per tick for Ŵ"));
  a.In("HistoryStackConfig").Visit(MakeField("capacity", &c.stack.capacity).Key("stack_size").Rule(">= 1").Meaning(
      "N windows in the history stack, L + 1 <= N <= 1024"));
  a.In("HistoryStackConfig").Visit(MakeField("window_s", &c.stack.window_s).Rule("> 0").Meaning(
      "Δt of the integral windows (5-26)"));
  a.In("HistoryStackConfig").Visit(MakeField("excitation_threshold", &c.stack.excitation_threshold).Rule("> 0").Meaning(
      "λ̲ of Assumption 5.6: T = the first time λ_min(Σ Y_l Y_lᵀ) >= λ̲; below N Δt²"));
  a.In("LearningFields").Visit(MakeField("initial_weights", &f.initial_weights).Names(kInitialWeightNames).Meaning(
      "Ŵ(0) = 0, or `truth`: s W (the simulator's W; a test of the premise, not a design)"));
  a.In("LearningFields").Visit(MakeField("initial_weights_scale", &f.initial_weights_scale).Meaning(
      "s of Ŵ(0) = s W with `truth`"));
}

template <class Archive>
void SerializeRelayController(Archive& a, supervisor::RelayDesignConfig& c) {
  a.In("RelayDesignConfig").Visit(MakeField("epsilon", &c.epsilon).Rule("in (0, 1]").Meaning("ϵ of (5-27)"));
  a.In("RelayDesignConfig").Visit(MakeField("predictor_substeps", &c.predictor_substeps).Rule(">= 1").Meaning(
      "RK4 steps per tick for the predictor (5-28)"));
}

template <class Archive>
void SerializeRelayDwell(Archive& a, supervisor::RelayDesignConfig& c) {
  a.In("RelayDesignConfig").Visit(MakeField("etilde_I", &c.etilde_I).Rule("> 0").Meaning(
      "ẽ_r,I: ‖ẽ_r‖ bound when the target is reached"));
  a.In("RelayDesignConfig").Visit(MakeField("etilde_M", &c.etilde_M).Rule("> 0").Meaning(
      "ẽ_r,M: ‖ẽ_r‖ bound until back in F (> ẽ_r,I)"));
  a.In("RelayDesignConfig").Visit(MakeField("eps_bar", &c.eps_bar).Rule(">= 0").Auto(
      "the plant's residual bound: 0 in span, a√2 outside").Meaning("ε̄, bound on ‖ε(x)‖ of (5-23)"));
  a.In("RelayDesignConfig").Visit(MakeField("d_bar_r", &c.d_bar_r).Rule(">= 0").Auto(
      "the disturbance's Euclidean bound").Meaning("d̄_r of Assumption 5.1"));
  a.In("RelayDesignConfig").Visit(MakeField("rates", &c.rates).Key("relay_rates").Names(kRatesNames).Meaning(
      "λ_r^u, δ_r^u of (5-46) at every exit from the learning state, or the `printed` pair of the text's budgets"));
  a.In("RelayDesignConfig").Visit(MakeField("printed_to_target_s", &c.printed_to_target_s).Rule("> 0").Meaning(
      "`printed`: the text's budget to the target (§5.5)"));
  a.In("RelayDesignConfig").Visit(MakeField("printed_in_F_by_s", &c.printed_in_F_by_s).Rule("> 0").Meaning(
      "`printed`: the text's budget to be back in F (§5.5)"));
  a.In("RelayDesignConfig").Visit(MakeField("exit_threshold", &c.exit_threshold).Rule("> 0").Meaning(
      "leave F once ‖e_r‖ <= this (m)"));
  a.In("RelayDesignConfig").Visit(MakeField("weight_error_factor", &c.weight_error_factor).Rule(">= 1").Meaning(
      "‖W̃‖ <= factor W̄ before T: 1 as Assumption 5.7 states, 2 the safe option"));
}

template <class Archive>
void SerializeRelayPlanner(Archive& a, planning::SwitchingTrajectoryOptions& o, supervisor::RelayDesignConfig& c,
                           RelayParts& parts) {
  a.In("SwitchingTrajectoryOptions").Visit(MakeField("partition_weights", &o.partition_weights).Key("weights").Meaning(
      "p₀..p₃ of the excursion (u0, u1 to the target, u2 on it, u3 back), summing to 1"));
  a.In("SwitchingTrajectoryOptions").Visit(MakeField("blend", &o.blend).Names(planning::kBlendKindNames).Meaning(
      "S(ρ) of (3-23), or `linear`"));
  a.In("SwitchingTrajectoryOptions").Visit(MakeField("cushion_depth_m", &o.cushion_depth_m).Key("cushion_depth").Rule(
      "> 0").Auto("ẽ_r,M").Meaning("‖Φ‖ of x_ε = x_b + Φ; at most the region's largest cushion"));
  a.In("SwitchingTrajectoryOptions").Visit(MakeField("intermediate_scale", &o.intermediate_scale).Rule("in (0, 1]").Meaning(
      "s of x_int = c + s (x_b − c): the point the relay circles in F while it learns"));
  a.In("SwitchingTrajectoryOptions").Visit(MakeField("intermediate_components", &o.intermediate_components).Rule(
      "indices in [0, n)").Meaning("components scaled by s"));
  a.In("RelayDesignConfig").Visit(MakeField("min_inside_s", &c.min_inside_s).Rule("> 0").Meaning(
      "the inside phase x_ε → x_int lasts at least this"));
  a.In("RelayDesignConfig").Visit(MakeField("min_excursion_s", &c.min_excursion_s).Rule("> 0").Meaning(
      "leave only for an excursion at least this long"));
  a.In("RelayDesignConfig").Visit(MakeField("max_excursion_s", &c.max_excursion_s).Rule("> 0").Meaning(
      "excursions last at most this (>= min_excursion_s)"));
  a.In("RelayParts").Visit(MakeField("feedback_timeout_s", &parts.feedback_timeout_s).Rule("> 0").Auto(
      "1.5 sensor periods").Meaning("feedback counts as lost when the newest measurement is older"));
}

/// The planner a relay scenario starts from (docs/FIDELITY.md, "Chapter 5: the relay").
planning::SwitchingTrajectoryOptions RelayPlannerDefaults() {
  planning::SwitchingTrajectoryOptions o;
  o.partition_weights = {0.0, 0.3, 0.3, 0.4};
  o.blend = planning::BlendKind::kSmootherStep;
  o.intermediate_scale = 0.8;
  o.intermediate_components = {0, 1};
  return o;
}

/// W: the fixed pattern W_i = (cos 1.3i, sin(0.7i + 0.4), 0.3 cos 0.5i), i = 0..L, scaled to ‖W‖_F = norm.
Eigen::MatrixXd PatternWeights(int basis_size, double norm) {
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(basis_size, kRelayDim);
  for (int i = 0; i < basis_size; ++i) {
    W(i, 0) = std::cos(1.3 * i);
    W(i, 1) = std::sin(0.7 * i + 0.4);
    W(i, 2) = 0.3 * std::cos(0.5 * i);
  }
  return W * (norm / W.norm());
}

/// f_r = Wᵀσ(x) (5-23) with σ the relay's basis, plus a [sin(3y), sin(3x), 0] outside the span.
std::shared_ptr<const models::Drift> MakeTrueDrift(const learning::TanhBasisConfig& basis_config,
                                                   const Eigen::MatrixXd& W, bool out_of_span, double amplitude) {
  auto basis = std::make_shared<const learning::TanhBasis>(basis_config);
  auto f = [basis, W, out_of_span, amplitude](const Vec& x, double, Vec& out) {
    learning::BasisVec sigma;
    basis->Evaluate(x, sigma);
    out.resize(kRelayDim);
    for (int j = 0; j < kRelayDim; ++j) {
      double sum = 0.0;
      for (int i = 0; i < basis->size(); ++i) sum += W(i, j) * sigma[i];
      out[j] = sum;
    }
    if (out_of_span) {
      out[0] += amplitude * std::sin(3.0 * x[1]);
      out[1] += amplitude * std::sin(3.0 * x[0]);
    }
  };
  // Lipschitz: ‖W‖_F ‖A‖₂ + 3 a √2 (the residual's).
  const double lip = W.norm() * basis->lipschitz_constant() + (out_of_span ? 3.0 * amplitude * std::sqrt(2.0) : 0.0);
  const std::string description =
      out_of_span ? fmt::format("W^T sigma(x) + {} [sin(3y), sin(3x), 0] (|W|_F = {})", amplitude, W.norm())
                  : fmt::format("W^T sigma(x) (|W|_F = {})", W.norm());
  return std::make_shared<const models::FunctionDrift>(kRelayDim, std::move(f), lip, description);
}

/// Γ: diagonal and positive definite ((5-29)), given as a number, a diagonal or rows.
Eigen::MatrixXd ReadGamma(YamlReader& learning, int basis_size) {
  const Eigen::MatrixXd gamma = learning.Matrix("gamma", basis_size);  // L + 1 can exceed a state's size
  const auto text = [&] {
    std::string out;
    for (int i = 0; i < basis_size; ++i) out += (i ? ", " : "") + fmt::format("{}", gamma(i, i));
    return "diagonal [" + out + "]";
  };
  if (!gamma.allFinite()) {
    learning.Fail("gamma", fmt::format("{} has non-finite entries; expected a finite diagonal matrix",
                                       learning.Dotted("gamma")));
  }
  if (!gamma.isDiagonal(0.0)) {
    learning.Fail("gamma", fmt::format("{} is not diagonal; expected a positive definite diagonal matrix (5-29)",
                                       learning.Dotted("gamma")));
  }
  if (!(gamma.diagonal().minCoeff() > 0.0)) {
    learning.Fail("gamma", fmt::format("{} = {}; expected a positive definite diagonal matrix (every entry > 0, (5-29))",
                                       learning.Dotted("gamma"), text()));
  }
  return Eigen::MatrixXd(gamma);
}

/// The learning section's rules that the field descriptions cannot state.
void CheckLearning(YamlReader& learning, const supervisor::RelayDesignConfig& c) {
  if (c.basis.neurons > learning::kMaxNeurons) {
    learning.Fail("neurons", fmt::format("{} = {}; expected an integer in 1..{}", learning.Dotted("neurons"),
                                         c.basis.neurons, learning::kMaxNeurons));
  }
  const int basis_size = c.basis.neurons + 1;
  if (c.stack.capacity < basis_size || c.stack.capacity > learning::kMaxStackCapacity) {
    learning.Fail("stack_size", fmt::format("{} = {}; expected an integer in {}..{} (below L + 1 = {} windows "
                                            "λ_min(Σ Y_l Y_lᵀ) is 0)",
                                            learning.Dotted("stack_size"), c.stack.capacity, basis_size,
                                            learning::kMaxStackCapacity, basis_size));
  }
  const double reachable = static_cast<double>(c.stack.capacity) * c.stack.window_s * c.stack.window_s;
  if (!(c.stack.excitation_threshold < reachable)) {
    learning.Fail("excitation_threshold",
                  fmt::format("{} = {}; expected < stack_size · window_s² = {} (λ_min(Σ Y_l Y_lᵀ) < N Δt² since "
                              "|tanh| < 1: above it T never comes)",
                              learning.Dotted("excitation_threshold"), c.stack.excitation_threshold, reachable));
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> Chapter5KeyTables() {
  const auto table = [](auto&& describe) {
    TableArchive archive;
    describe(archive);
    return archive.Table();
  };
  TruePlant plant;
  supervisor::RelayDesignConfig design;
  LearningFields learning;
  planning::SwitchingTrajectoryOptions planner = RelayPlannerDefaults();
  RelayParts parts;
  return {
      {"chapter5 plant", table([&](auto& a) { plant.Serialize(&a.In("TruePlant")); })},
      {"chapter5 learning", table([&](auto& a) { SerializeLearning(a, design, learning); })},
      {"chapter5 controller", table([&](auto& a) { SerializeRelayController(a, design); })},
      {"chapter5 dwell", table([&](auto& a) { SerializeRelayDwell(a, design); })},
      {"chapter5 planner", table([&](auto& a) { SerializeRelayPlanner(a, planner, design, parts); })},
  };
}

void ParseChapter5(YamlReader& r, Scenario& s) {
  r.Choice("design", {"chapter5-relay"}, std::string("chapter5-relay"));
  s.design = "chapter5-relay";
  s.dim = r.Integer("state_dim", kRelayDim);
  if (s.dim != kRelayDim) {
    r.Fail("state_dim", fmt::format("state_dim = {}; expected 3 for design chapter5-relay (x_r = (x, y, θ) of §5.5)",
                                    s.dim));
  }
  const int n = kRelayDim;

  ReadSection(r.Child("timing"), n, [&](auto& a) { SerializeTiming(a, s.simulation); });
  s.simulation.duration_s = r.Number("duration_s", std::nullopt, "> 0");
  s.simulation.seed = r.Seed("seed", 1);
  const double T = s.simulation.control_period_s;

  TruePlant plant;
  ReadSection(r.Child("plant"), n, [&](auto& a) { plant.Serialize(&a.In("TruePlant")); });
  {
    YamlReader initial = r.Child("initial");
    s.x0 = initial.Vector("x", n);
    s.x_hat0 = initial.Vector("x_hat", n, s.x0);
    initial.RejectUnknownKeys();
  }
  nlohmann::json region_geometry, path_geometry;
  const regions::ShapedRegionPtr shaped_region = ReadRegionSection(r.Child("region"), n, region_geometry);
  s.region = shaped_region;
  s.path = ReadPathSection(r.Child("path"), n, path_geometry);
  s.simulation.disturbance = ReadDisturbance(r.Child("disturbance", true), n, T);
  s.simulation.sensor.period_s = T;  // auto
  ReadSection(r.Child("sensor", true), n, [&](auto& a) { SerializeSensor(a, s.simulation.sensor); });
  YamlReader odometry = r.Child("odometry", true);
  ReadSection(odometry, n, [&](auto& a) { SerializeOdometry(a, s.simulation.odometry); });
  ReadSection(r.Child("output", true), n, [&](auto& a) { SerializeOutput(a, s.simulation); });
  if (auto error = s.simulation.Validate(); !error.empty()) r.Fail("timing", error);
  if (s.simulation.odometry.enabled) {
    odometry.Fail("enabled", "odometry.enabled = true; expected false for design chapter5-relay (its predictor (5-28) "
                             "takes the command, not a measured velocity)");
  }

  // The disturbance the design assumes: the bounds of the unscaled distribution.
  sim::DisturbanceConfig assumed = s.simulation.disturbance;
  assumed.scale = 1.0;
  const sim::Disturbance nominal(assumed, n, 0);

  RelayParts parts;
  supervisor::RelayDesignConfig& c = parts.design;
  c.basis.input_dim = n;
  // learning: σ, Γ, W̄, k_CL, the stack.
  LearningFields learning_fields;
  YamlReader learning = r.Child("learning");
  {
    YamlArchive archive(learning, n);
    SerializeLearning(archive, c, learning_fields);
  }
  CheckLearning(learning, c);
  c.basis.seed = static_cast<std::uint64_t>(learning_fields.basis_seed);
  c.gains.learning_rate = ReadGamma(learning, c.basis.neurons + 1);
  learning.RejectUnknownKeys();

  // The true drift on the relay's basis (known to the simulator only).
  const bool out_of_span = plant.variant == DriftVariant::kOutOfSpan;
  parts.variant = std::string(NameOf(EnumNames<DriftVariant>(kVariantNames), plant.variant));
  parts.true_weights = PatternWeights(c.basis.neurons + 1, plant.weight_norm);
  s.plant = MakeTrueDrift(c.basis, parts.true_weights, out_of_span, plant.residual_amplitude);
  s.model = nullptr;  // the relay's model is its network
  if (learning_fields.initial_weights == InitialWeights::kTruth) {
    c.initial_weights = learning_fields.initial_weights_scale * parts.true_weights;
    if (!(c.initial_weights.norm() <= c.gains.weight_bound)) {
      learning.Fail("initial_weights_scale",
                    fmt::format("{} = {} gives |W_hat(0)|_F = {}; expected <= learning.weight_bound = {} (the projection's "
                                "set)",
                                learning.Dotted("initial_weights_scale"), learning_fields.initial_weights_scale,
                                c.initial_weights.norm(), c.gains.weight_bound));
    }
  }

  YamlReader controller = r.Child("controller");
  {
    YamlArchive archive(controller, n);
    SerializeRelayController(archive, c);
  }
  c.k_r = controller.Matrix("k_r", n);
  if (!c.k_r.allFinite() || !c.k_r.isApprox(c.k_r.transpose(), 0.0) ||
      !(Eigen::SelfAdjointEigenSolver<Mat>(c.k_r, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() > 0.0)) {
    std::string rows;
    for (Eigen::Index i = 0; i < c.k_r.rows(); ++i) {
      std::string row;
      for (Eigen::Index j = 0; j < c.k_r.cols(); ++j) row += (j ? ", " : "") + fmt::format("{}", c.k_r(i, j));
      rows += (i ? ", [" : "[") + row + "]";
    }
    controller.Fail("k_r", fmt::format("{} = [{}]; expected a symmetric positive definite matrix (k_r of (5-27))",
                                       controller.Dotted("k_r"), rows));
  }
  controller.RejectUnknownKeys();

  YamlReader dwell = r.Child("dwell");
  dwell.Choice("condition", {"thm5.1"}, std::string("thm5.1"));
  c.eps_bar = out_of_span ? plant.residual_amplitude * std::sqrt(2.0) : 0.0;  // auto: ‖a [sin, sin, 0]‖ <= a√2
  c.d_bar_r = nominal.NormBound();                                             // auto
  {
    YamlArchive archive(dwell, n);
    SerializeRelayDwell(archive, c);
  }
  if (!(c.etilde_I < c.etilde_M)) {
    dwell.Fail("etilde_I", fmt::format("dwell.etilde_I = {}; expected < dwell.etilde_M = {}", c.etilde_I, c.etilde_M));
  }
  // As if learned (a negative control): (5-46) with this ‖W̃‖ in place of its bound.
  if (const auto assumed_error = AutoOrNumber(dwell, "assumed_weight_error", ">= 0")) c.assumed_weight_error = *assumed_error;
  if (c.rates == supervisor::RelayRatesMode::kPrinted) {
    Within(dwell, "printed_to_target_s", [&] {
      return theory::PrintedRelayRates(c.printed_to_target_s, c.printed_in_F_by_s, c.etilde_I, c.etilde_M);
    });
  }
  dwell.RejectUnknownKeys();

  YamlReader planner = r.Child("planner", true);
  planning::SwitchingTrajectoryOptions o = RelayPlannerDefaults();
  o.cushion_depth_m = c.etilde_M;                                  // auto: the inscribed ball of radius ẽ_r,M (§5.4.3)
  parts.feedback_timeout_s = 1.5 * s.simulation.sensor.period_s;  // auto
  {
    YamlArchive archive(planner, n);
    SerializeRelayPlanner(archive, o, c, parts);
  }
  if (o.cushion_depth_m > shaped_region->MaxCushionDepth()) {
    planner.Fail("cushion_depth", fmt::format("planner.cushion_depth = {} exceeds the region's largest cushion {}; set "
                                              "planner.cushion_depth <= {} (auto: dwell.etilde_M)",
                                              o.cushion_depth_m, shaped_region->MaxCushionDepth(),
                                              shaped_region->MaxCushionDepth()));
  }
  c.trajectory = Within(planner, "weights", [&] {
    return std::make_shared<const planning::SwitchingTrajectory>(shaped_region, s.path, o);
  });
  planner.RejectUnknownKeys();
  if (auto error = c.Validate(); !error.empty()) r.Fail("planner", "supervisor: " + error);
  r.RejectUnknownKeys();
  if (!s.region->Contains(s.x0)) {
    YamlReader initial = r.Child("initial");
    initial.Fail("x", "initial.x lies outside the feedback region (Assumption 5.3: the relay starts in F)");
  }
  s.relay = parts;

  const auto vec = [](const Vec& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  const learning::TanhBasis basis(c.basis);
  nlohmann::json weights = nlohmann::json::array();
  for (Eigen::Index i = 0; i < parts.true_weights.rows(); ++i) {
    weights.push_back({parts.true_weights(i, 0), parts.true_weights(i, 1), parts.true_weights(i, 2)});
  }
  nlohmann::json learning_json = SectionJson([&](auto& a) { SerializeLearning(a, c, learning_fields); });
  learning_json["gamma_diagonal"] = std::vector<double>(c.gains.learning_rate.diagonal().data(),
                                                        c.gains.learning_rate.diagonal().data() + c.basis.neurons + 1);
  learning_json["basis"] = {{"description", basis.Describe()},
                            {"lipschitz", basis.lipschitz_constant()},
                            {"sup_norm_bound", basis.sup_norm_bound()}};
  nlohmann::json dwell_json = SectionJson([&](auto& a) { SerializeRelayDwell(a, c); });
  dwell_json["assumed_weight_error"] = c.assumed_weight_error ? nlohmann::json(*c.assumed_weight_error) : nlohmann::json(nullptr);
  if (c.rates == supervisor::RelayRatesMode::kPrinted) {
    const theory::RelayRates printed =
        theory::PrintedRelayRates(c.printed_to_target_s, c.printed_in_F_by_s, c.etilde_I, c.etilde_M);
    dwell_json["printed_lambda_r_u"] = printed.lambda_r_u;
    dwell_json["printed_delta_r_u"] = printed.delta_r_u;
  }
  nlohmann::json controller_json = SectionJson([&](auto& a) { SerializeRelayController(a, c); });
  controller_json["k_r_diagonal"] = vec(c.k_r.diagonal());
  nlohmann::json plant_json = SectionJson([&](auto& a) { plant.Serialize(&a.In("TruePlant")); });
  plant_json["description"] = s.plant->Describe();
  plant_json["true_weights"] = weights;
  plant_json["eps_bar_of_variant"] = out_of_span ? plant.residual_amplitude * std::sqrt(2.0) : 0.0;
  s.metadata = {
      {"scenario", s.name},
      {"description", s.description},
      {"source", s.source},
      {"seed", s.simulation.seed},
      {"state_dim", n},
      {"d_bar", c.d_bar_r},
      {"eps_bar", c.eps_bar},
      {"plant", plant_json},
      {"learning", learning_json},
      {"region", RegionMetadata(*shaped_region, region_geometry)},
      {"path", {{"description", s.path->Describe()}, {"geometry", path_geometry}}},
      {"planner", SectionJson([&](auto& a) { SerializeRelayPlanner(a, o, c, parts); })},
      {"controller", controller_json},
      {"dwell", dwell_json},
      {"timing", SectionJson([&](auto& a) { SerializeTiming(a, s.simulation); })},
      {"sensor", SectionJson([&](auto& a) { SerializeSensor(a, s.simulation.sensor); })},
      {"odometry", SectionJson([&](auto& a) { SerializeOdometry(a, s.simulation.odometry); })},
      {"output", SectionJson([&](auto& a) { SerializeOutput(a, s.simulation); })},
      {"x0", vec(s.x0)},
      {"x_hat0", vec(s.x_hat0)},
      {"control_period_s", T},
      {"duration_s", s.simulation.duration_s},
      {"record_every", s.simulation.record_every},
  };
  // The design's identity, its condition, bounds, phases and budget kinds, as the design states them.
  const nlohmann::json facts = sim::DesignMetadata(MakeSupervisor(s));
  for (const auto& [key, value] : facts.items()) s.metadata[key] = value;
}

}  // namespace dwell::scenario::detail
