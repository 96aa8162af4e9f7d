/// _dwell.learning: the chapter 5 relay's neural network and its integral
/// concurrent learning (include/dwell/learning/): the basis σ(x) = tanh(Ax + b)
/// with a bias unit (5-23)-(5-25), the network Ŵᵀσ(x), the history stack
/// (Y_l, b_l; λ_min(Σ Y_l Y_lᵀ), T latched) and the update law (5-29) of the
/// Learner, each exactly as the relay design steps them.

#include <cstdint>

#include "common.hpp"
#include "dwell/learning/learner.hpp"

namespace dwell::python {

using namespace pybind11::literals;
namespace {

constexpr const char* kLearningWhose = "the network";

// Matrices and vectors larger than a state (W_hat, sigma, A, Gamma) as numpy arrays: common.hpp's casters
// are for Vec and Mat only, and pybind11/eigen.h is not used in the module.
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <class Derived>
py::array_t<double> ToArray(const Eigen::DenseBase<Derived>& m) {
  if (m.cols() == 1) {
    py::array_t<double> out(static_cast<py::ssize_t>(m.rows()));
    auto w = out.mutable_unchecked<1>();
    for (Eigen::Index i = 0; i < m.rows(); ++i) w(i) = m(i, 0);
    return out;
  }
  py::array_t<double> out({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto w = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  return out;
}

Eigen::MatrixXd MatrixOf(const Array& a, const char* what) {
  if (a.ndim() != 2) throw py::value_error(std::string(what) + ": expected a 2-d array");
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j) m(i, j) = a.at(i, j);
  return m;
}

Eigen::VectorXd VectorOf(const Array& a, const char* what) {
  if (a.ndim() != 1) throw py::value_error(std::string(what) + ": expected a 1-d array");
  Eigen::VectorXd v(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v[i] = a.at(i);
  return v;
}

void RequireInputs(const learning::Learner& l, const Vec& x_r, const Vec& e_r, const Vec& control) {
  const int n = l.network().state_dim();
  RequireDim("x_r", x_r, n, kLearningWhose);
  RequireDim("e_r", e_r, n, kLearningWhose);
  RequireDim("control_since_last", control, n, kLearningWhose);
}

}  // namespace

void InitLearning(py::module_& m) {
  using namespace learning;

  py::class_<TanhBasisConfig>(m, "TanhBasisConfig",
                              "sigma(x) = [tanh(A x + b); 1] (5-23)-(5-25): A (L x n) and b drawn once from mt19937_64(seed),\n"
                              "A_ij ~ U[-input_scale, input_scale), b_i ~ U[-bias_scale, bias_scale).")
      .def(py::init([](int input_dim, int neurons, std::uint64_t seed, double input_scale, double bias_scale) {
             return TanhBasisConfig{input_dim, neurons, seed, input_scale, bias_scale};
           }),
           "input_dim"_a = 3, "neurons"_a = 16, "seed"_a = 1, "input_scale"_a = 1.0, "bias_scale"_a = 1.0)
      .def_readwrite("input_dim", &TanhBasisConfig::input_dim, "n, 1..MAX_STATE_DIM")
      .def_readwrite("neurons", &TanhBasisConfig::neurons, "L, 1..32")
      .def_readwrite("seed", &TanhBasisConfig::seed)
      .def_readwrite("input_scale", &TanhBasisConfig::input_scale, "> 0")
      .def_readwrite("bias_scale", &TanhBasisConfig::bias_scale, ">= 0");

  py::class_<TanhBasis>(m, "TanhBasis", "The fixed basis sigma(x) of the relay's network (5-23)-(5-25).")
      .def(py::init<const TanhBasisConfig&>(), "config"_a = TanhBasisConfig{})
      .def(py::init([](const Array& A, const Array& b) {
             return TanhBasis(MatrixOf(A, "input_weights"), VectorOf(b, "biases"));
           }),
           "input_weights"_a, "biases"_a, "A basis with the given A (L x n) and b (L).")
      .def_property_readonly("input_dim", &TanhBasis::input_dim)
      .def_property_readonly("neurons", &TanhBasis::neurons)
      .def_property_readonly("size", &TanhBasis::size, "L + 1 (the bias unit)")
      .def_property_readonly("lipschitz_constant", &TanhBasis::lipschitz_constant, "Lip sigma = ||A||_2 (c2 of (5-40))")
      .def_property_readonly("sup_norm_bound", &TanhBasis::sup_norm_bound, "sup ||sigma|| <= sqrt(L + 1) (c3 of (5-40))")
      .def_property_readonly("input_weights", [](const TanhBasis& b) { return ToArray(b.input_weights()); })
      .def_property_readonly("biases", [](const TanhBasis& b) { return ToArray(b.biases()); })
      .def(
          "evaluate",
          [](const TanhBasis& b, const Vec& x) {
            RequireDim("x", x, b.input_dim(), kLearningWhose);
            BasisVec out;
            b.Evaluate(x, out);
            return ToArray(out);
          },
          "x"_a, "sigma(x), L + 1 entries (the last is the bias unit, 1).")
      .def("__repr__", &TanhBasis::Describe);

  py::class_<NetworkGains>(m, "NetworkGains", "The update law's gains (5-29): Gamma, W_bar, k_CL, the projection's margin.")
      .def(py::init([](const std::optional<Array>& learning_rate, double weight_bound, double concurrent_learning_gain,
                       double projection_margin, int substeps) {
             return NetworkGains{learning_rate ? MatrixOf(*learning_rate, "learning_rate") : Eigen::MatrixXd(),
                                 weight_bound, concurrent_learning_gain, projection_margin, substeps};
           }),
           "learning_rate"_a = py::none(), "weight_bound"_a = 2.0, "concurrent_learning_gain"_a = 0.7,
           "projection_margin"_a = 0.01, "substeps"_a = 1)
      .def_property(
          "learning_rate", [](const NetworkGains& g) { return ToArray(g.learning_rate); },
          [](NetworkGains& g, const Array& a) { g.learning_rate = MatrixOf(a, "learning_rate"); },
          "Gamma, (L+1) x (L+1) diagonal; empty: identity")
      .def_readwrite("weight_bound", &NetworkGains::weight_bound, "W_bar: ||W_hat||_F <= W_bar (the projection)")
      .def_readwrite("concurrent_learning_gain", &NetworkGains::concurrent_learning_gain, "k_CL")
      .def_readwrite("projection_margin", &NetworkGains::projection_margin)
      .def_readwrite("substeps", &NetworkGains::substeps, "RK4 steps of (5-29) per tick");

  py::class_<NetworkState>(m, "NetworkState", "W_hat ((L+1) x n) and the projection's clamp counters.")
      .def_property(
          "W_hat", [](const NetworkState& s) { return ToArray(s.W_hat); },
          [](NetworkState& s, const Array& a) {
            const Eigen::MatrixXd w = MatrixOf(a, "W_hat");
            if (w.rows() != s.W_hat.rows() || w.cols() != s.W_hat.cols()) {
              throw py::value_error("W_hat: expected a matrix of the network's shape");
            }
            s.W_hat = w;
          })
      .def_readonly("projection_clamps", &NetworkState::projection_clamps)
      .def_readonly("largest_clamped_overshoot", &NetworkState::largest_clamped_overshoot)
      .def("copy", [](const NetworkState& s) { return s; });

  py::class_<Network>(m, "Network", "The relay's drift estimate W_hat^T sigma(x) and the gains of its update law.")
      .def(py::init<TanhBasis, const NetworkGains&>(), "basis"_a, "gains"_a = NetworkGains{})
      .def_property_readonly("basis", &Network::basis)
      .def_property_readonly("state_dim", &Network::state_dim)
      .def_property_readonly("basis_size", &Network::basis_size)
      .def_property_readonly("weight_bound", &Network::weight_bound)
      .def_property_readonly("concurrent_learning_gain", &Network::concurrent_learning_gain)
      .def_property_readonly("learning_rate_min", &Network::learning_rate_min, "lambda_min(Gamma)")
      .def_property_readonly("learning_rate_max", &Network::learning_rate_max, "lambda_max(Gamma)")
      .def(
          "make_state",
          [](const Network& n, const std::optional<Array>& initial) {
            return initial ? n.MakeState(MatrixOf(*initial, "initial_weights")) : n.MakeState();
          },
          "initial_weights"_a = py::none(), "W_hat = 0, or the given (L+1) x n weights (finite, ||W||_F <= W_bar).")
      .def(
          "estimate",
          [](const Network& n, const NetworkState& s, const Vec& x) {
            RequireDim("x", x, n.state_dim(), kLearningWhose);
            Vec f_hat;
            n.Estimate(s, x, f_hat);
            return f_hat;
          },
          "state"_a, "x"_a, "W_hat^T sigma(x), the drift estimate of (5-27)/(5-28).")
      .def("__repr__", &Network::Describe);

  py::enum_<StackEvent>(m, "StackEvent", "What a tick did to the history stack.")
      .value("NONE", StackEvent::kNone)
      .value("ADDED", StackEvent::kAdded)
      .value("REPLACED", StackEvent::kReplaced)
      .value("REJECTED", StackEvent::kRejected)
      .value("FROZEN", StackEvent::kFrozen)
      .value("REFUSED", StackEvent::kRefused);
  py::enum_<UpdateCase>(m, "UpdateCase", "The four cases of the update law (5-29).")
      .value("GRADIENT", UpdateCase::kGradient)
      .value("FROZEN", UpdateCase::kFrozen)
      .value("GRADIENT_CONCURRENT", UpdateCase::kGradientConcurrent)
      .value("CONCURRENT", UpdateCase::kConcurrent);

  py::class_<HistoryStackConfig>(m, "HistoryStackConfig", "N windows of length Delta t; lambda_bar of Assumption 5.6.")
      .def(py::init([](int capacity, double window_s, double excitation_threshold) {
             return HistoryStackConfig{capacity, window_s, excitation_threshold};
           }),
           "capacity"_a = 20, "window_s"_a = 0.5, "excitation_threshold"_a = 1e-3)
      .def_readwrite("capacity", &HistoryStackConfig::capacity, "N, L + 1 <= N <= 1024")
      .def_readwrite("window_s", &HistoryStackConfig::window_s, "Delta t > 0")
      .def_readwrite("excitation_threshold", &HistoryStackConfig::excitation_threshold, "lambda_bar");

  py::class_<HistoryStackState>(m, "HistoryStackState",
                                "The stored windows (Y_l, b_l), A = sum Y_l Y_l^T, B = sum Y_l b_l^T, lambda_min(A) and T.")
      .def_readonly("count", &HistoryStackState::count)
      .def_property_readonly("Y", [](const HistoryStackState& s) {
        py::list out;
        for (int l = 0; l < s.count; ++l) out.append(ToArray(s.Y[static_cast<std::size_t>(l)]));
        return out;
      }, "Y_l = integral of sigma over window l, the stored ones")
      .def_property_readonly("b", [](const HistoryStackState& s) {
        py::list out;
        for (int l = 0; l < s.count; ++l) out.append(ToArray(s.b[static_cast<std::size_t>(l)]));
        return out;
      }, "b_l = x(t_l) - x(t_l - Delta t) - integral of the control terms")
      .def_property_readonly("A", [](const HistoryStackState& s) { return ToArray(s.A); }, "sum Y_l Y_l^T")
      .def_property_readonly("B", [](const HistoryStackState& s) { return ToArray(s.B); }, "sum Y_l b_l^T")
      .def_readonly("lambda_min", &HistoryStackState::lambda_min, "non-decreasing")
      .def_readonly("excited", &HistoryStackState::excited, "lambda_min >= lambda_bar has happened (t >= T)")
      .def_readonly("excitation_time_s", &HistoryStackState::excitation_time_s, "T, valid when excited")
      .def_readonly("windows_closed", &HistoryStackState::windows_closed)
      .def_readonly("windows_discarded", &HistoryStackState::windows_discarded)
      .def_readonly("replacements", &HistoryStackState::replacements)
      .def_readonly("rejections", &HistoryStackState::rejections)
      .def("copy", [](const HistoryStackState& s) { return s; });

  py::class_<HistoryStack>(m, "HistoryStack", "The history stack of integral concurrent learning (no measured x_dot).")
      .def(py::init<const Network&, const HistoryStackConfig&>(), "network"_a, "config"_a = HistoryStackConfig{})
      .def_property_readonly("capacity", &HistoryStack::capacity)
      .def_property_readonly("window_s", &HistoryStack::window_s)
      .def_property_readonly("excitation_threshold", &HistoryStack::excitation_threshold)
      .def("make_state", &HistoryStack::MakeState)
      .def(
          "record",
          [](const HistoryStack& h, HistoryStackState& state, double t_s, const Vec& x, const Array& sigma_array,
             bool measured_in_F, const Vec& control_since_last) {
            RequireDim("x", x, h.state_dim(), kLearningWhose);
            RequireDim("control_since_last", control_since_last, h.state_dim(), kLearningWhose);
            const Eigen::VectorXd sigma = VectorOf(sigma_array, "sigma");
            if (sigma.size() != h.basis_size()) throw py::value_error("sigma: expected basis_size entries");
            return h.Record(state, t_s, x, BasisVec(sigma), measured_in_F, control_since_last);
          },
          "state"_a, "t_s"_a, "x"_a, "sigma"_a, "measured_in_F"_a, "control_since_last"_a,
          "One tick: extend or close the open window (stored only if measured in F throughout), or freeze.")
      .def_static(
          "min_eigenvalue",
          [](const Array& a) {
            const Eigen::MatrixXd A = MatrixOf(a, "A");
            if (A.rows() != A.cols() || A.rows() > kMaxBasisSize) {
              throw py::value_error("A: expected a square matrix of at most 33 x 33");
            }
            return HistoryStack::MinEigenvalue(GramMat(A));
          },
          "A"_a);

  py::class_<LearnerState>(m, "LearnerState", "The network's and the stack's state: the learning part of the relay's.")
      .def_readwrite("network", &LearnerState::network)
      .def_readwrite("stack", &LearnerState::stack)
      .def("copy", [](const LearnerState& s) { return s; });
  py::class_<LearningStatus>(m, "LearningStatus", "What one learning tick did.")
      .def_readonly("accepted", &LearningStatus::accepted, "False: refused input, nothing changed")
      .def_readonly("stack_event", &LearningStatus::stack_event)
      .def_readonly("update_case", &LearningStatus::update_case);

  py::class_<Learner>(m, "Learner", "Network + history stack, stepped once per tick as the relay design steps them.")
      .def(py::init<Network, const HistoryStackConfig&>(), "network"_a, "stack_config"_a = HistoryStackConfig{})
      .def_property_readonly("network", &Learner::network)
      .def_property_readonly("stack", &Learner::stack)
      .def(
          "make_state",
          [](const Learner& l, const std::optional<Array>& initial) {
            return initial ? l.MakeState(MatrixOf(*initial, "initial_weights")) : l.MakeState();
          },
          "initial_weights"_a = py::none())
      .def(
          "step",
          [](const Learner& l, LearnerState& state, double t_s, double dt_s, const Vec& x_r, bool measured_in_F,
             const Vec& e_r, const Vec& control_since_last) {
            RequireInputs(l, x_r, e_r, control_since_last);
            return l.Step(state, t_s, dt_s, x_r, measured_in_F, e_r, control_since_last);
          },
          "state"_a, "t_s"_a, "dt_s"_a, "x_r"_a, "measured_in_F"_a, "e_r"_a, "control_since_last"_a,
          "One tick: sigma(x_r), the stack's record and the update law (5-29) over dt_s (case by the mode and T).");
}

}  // namespace dwell::python
