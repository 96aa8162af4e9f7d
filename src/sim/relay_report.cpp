#include "dwell/sim/relay_report.hpp"

#include <fmt/format.h>

#include <iterator>

#include "dwell/sim/run_output.hpp"

namespace dwell::sim {

namespace {
constexpr double kTimeSlackS = 1e-9;  ///< a tick's time against a budget: rounding of t = k T
}  // namespace

bool RelayExcursionReport::TargetViolated(double etilde_I) const {
  if (target_s < 0.0) return back();  // back in F without having reached the target
  return etilde_at_target > etilde_I || target_s - exit_s > budgets.to_target_s + kTimeSlackS;
}

bool RelayExcursionReport::Late(double run_end_s) const {
  const double out_s = (back() ? back_s : run_end_s) - exit_s;
  return out_s > budgets.in_F_by_s + kTimeSlackS;
}

int RelayReport::TargetViolations() const {
  int n = 0;
  for (const auto& e : excursions) n += e.TargetViolated(etilde_I) ? 1 : 0;
  return n;
}

int RelayReport::BoundViolations() const {
  int n = 0;
  for (const auto& e : excursions) n += e.BoundViolated(etilde_M) ? 1 : 0;
  return n;
}

int RelayReport::LateReturns() const {
  int n = 0;
  for (const auto& e : excursions) n += e.Late(run_end_s) ? 1 : 0;
  return n;
}

std::string RelayReportToCsv(const RelayReport& r) {
  std::string out =
      "excursion,exit_s,lambda_r_u,delta_r_u,budget_to_target_s,budget_in_F_s,weight_error_bound,weight_error_at_exit,"
      "max_weight_error,lambda_min,excited,ehat_at_exit,time_to_target_s,etilde_at_target,peak_etilde,time_back_s,"
      "target_violated,bound_violated,late\n";
  for (const RelayExcursionReport& e : r.excursions) {
    const double to_target = e.target_s >= 0.0 ? e.target_s - e.exit_s : -1.0;
    const double back = e.back() ? e.back_s - e.exit_s : -1.0;
    fmt::format_to(std::back_inserter(out),
                   "{},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{},{:.12g},{:.12g},{:.12g},"
                   "{:.12g},{:.12g},{},{},{}\n",
                   e.index, e.exit_s, e.rates.lambda_r_u, e.rates.delta_r_u, e.budgets.to_target_s, e.budgets.in_F_by_s,
                   e.weight_error_bound, e.weight_error_at_exit, e.max_weight_error, e.lambda_min, int(e.excited),
                   e.ehat_at_exit, to_target, e.etilde_at_target, e.peak_etilde, back, int(e.TargetViolated(r.etilde_I)),
                   int(e.BoundViolated(r.etilde_M)), int(e.Late(r.run_end_s)));
  }
  return out;
}

nlohmann::json RelayReportToJson(const RelayReport& r) {
  int back = 0;
  for (const auto& e : r.excursions) back += e.back() ? 1 : 0;
  nlohmann::json j = {
      {"excursions", static_cast<int>(r.excursions.size())},
      {"back_in_F", back},
      {"etilde_I", r.etilde_I},
      {"etilde_M", r.etilde_M},
      {"target_violations", r.TargetViolations()},
      {"bound_violations", r.BoundViolations()},
      {"late_returns", r.LateReturns()},
      {"violations", r.Violations()},
      {"excited", r.excited},
      {"excitation_time_s", RealToJson(r.excitation_time_s)},
      {"final_lambda_min", RealToJson(r.final_lambda_min)},
      {"final_weight_error", RealToJson(r.final_weight_error)},
      {"final_weight_error_bound", RealToJson(r.final_weight_error_bound)},
  };
  const auto exit_json = [](const RelayExcursionReport& e) {
    return nlohmann::json{{"exit_s", RealToJson(e.exit_s)},
                          {"budget_to_target_s", RealToJson(e.budgets.to_target_s)},
                          {"budget_in_F_s", RealToJson(e.budgets.in_F_by_s)},
                          {"weight_error_bound", RealToJson(e.weight_error_bound)},
                          {"weight_error_at_exit", RealToJson(e.weight_error_at_exit)},
                          {"lambda_min", RealToJson(e.lambda_min)}};
  };
  j["first_exit"] = r.excursions.empty() ? nlohmann::json(nullptr) : exit_json(r.excursions.front());
  j["last_exit"] = r.excursions.empty() ? nlohmann::json(nullptr) : exit_json(r.excursions.back());
  return j;
}

}  // namespace dwell::sim
