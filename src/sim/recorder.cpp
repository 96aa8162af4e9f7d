#include "dwell/sim/recorder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "dwell/error.hpp"

namespace dwell::sim {
namespace {

/// Collects the column names of ListAgentColumns.
struct NameCollector {
  std::vector<std::string>& names;
  const std::string& prefix;
  int dim;
  int input_dim;
  template <class Value>
  void Scalar(const char* name, Value /*value*/) {
    names.push_back(prefix + name);
  }
  template <class Value>
  void Vector(const char* name, Value /*value*/) {
    for (int i = 0; i < dim; ++i) names.push_back(fmt::format("{}{}_{}", prefix, name, i));
  }
  template <class Value>
  void Input(const char* name, Value /*value*/) {
    for (int i = 0; i < input_dim; ++i) names.push_back(fmt::format("{}{}_{}", prefix, name, i));
  }
};

}  // namespace

Recorder::Recorder(int dim, Options options)
    : dim_(dim), input_dim_(options.input_dim == 0 ? dim : options.input_dim), options_(std::move(options)) {
  if (dim < 1 || dim > kMaxStateDim) {
    throw InvalidParameter("dim", fmt::format("recorder: dim = {}; expected 1..{}", dim, kMaxStateDim));
  }
  if (options_.record_every < 1) {
    throw InvalidParameter(
        "record_every", fmt::format("recorder: record_every = {}; expected >= 1", options_.record_every));
  }
  if (input_dim_ < 1 || input_dim_ > kMaxStateDim) {
    throw InvalidParameter("input_dim", fmt::format("recorder: input_dim = {}; expected 0 (the state dimension) or 1..{}",
                                                    options_.input_dim, kMaxStateDim));
  }
  if (options_.time_column) table_.columns.emplace_back("t");
  const std::size_t before = table_.columns.size();
  NameCollector collector{table_.columns, options_.prefix, dim_, input_dim_};
  ListAgentColumns(collector);
  if (options_.values.size() > supervisor::kMaxDesignValues) {
    throw InvalidParameter("values", fmt::format("recorder: {} design values; expected at most {}",
                                                 options_.values.size(), supervisor::kMaxDesignValues));
  }
  for (const std::string& name : options_.values) table_.columns.push_back(options_.prefix + name);
  value_count_ = options_.values.size();
  agent_width_ = table_.columns.size() - before;
  row_.resize(table_.columns.size() + kMaxStateDim);  // the room Record's padded copies write past the row
  if (options_.sink != nullptr) {
    hand_on_at_ = kSinkBlockRows * table_.columns.size();
    options_.sink->Begin(table_.columns);
  }
}

void Recorder::Reserve(std::int64_t last_tick) {
  if (last_tick < 0) return;
  auto rows = static_cast<std::size_t>(last_tick / options_.record_every + 2);
  if (options_.sink != nullptr) rows = std::min(rows, kSinkBlockRows);
  table_.values.reserve(rows * table_.columns.size());
}

void Recorder::HandOn() {
  const std::size_t columns = table_.columns.size();
  options_.sink->Rows(table_.values.data(), table_.values.size() / columns, columns);
  table_.values.clear();  // the capacity stays: the next block reuses it
}

Table Recorder::TakeTable() {
  if (options_.sink != nullptr && !sink_finished_) {
    if (!table_.values.empty()) HandOn();
    options_.sink->Finish();
    sink_finished_ = true;
    hand_on_at_ = static_cast<std::size_t>(-1);
  }
  return std::move(table_);
}

}  // namespace dwell::sim
