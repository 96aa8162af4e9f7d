#pragma once
/// The time-series recorder of one agent: one row per recorded tick with the
/// true state, the supervisor's estimate, reference and command, its mode,
/// phase, cycle, bound and budget, and the true errors. The columns are listed
/// once, in ListAgentColumns below: adding a column is one line there.
///
/// Without a prefix the columns are those of every run directory's
/// timeseries.csv (t, x_0.., x_hat_0.., x_sigma_0.., v_0.., mode, ...). With a
/// prefix ("relay.", "e1.") every agent column is prefixed (relay.x_0,
/// e1.x_hat_0), so a world can keep several agents side by side: either one
/// Recorder per agent, or one row assembled from each agent's WriteRow after a
/// single "t" (Options::time_column = false).
///
/// Record() is called every tick and keeps tick 0 and then one tick in
/// `record_every`; the only allocation is the table's growth (Reserve()
/// avoids it for a run of known length). With a RowSink (Options::sink) the
/// rows go to it in blocks of kSinkBlockRows as they are recorded, and the
/// table keeps one block at most: memory flat in the run's length (a run
/// directory's timeseries.csv, written as the run goes). Not a metrics
/// source: metrics come from every tick (cycle_analysis.hpp), never from the
/// decimated record.

#include <algorithm>
#include <cstring>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "dwell/math/vector.hpp"
#include "dwell/sim/design_facts.hpp"
#include "dwell/supervisor/supervisor.hpp"

namespace dwell::sim {

/// Column names and row-major values.
struct Table {
  std::vector<std::string> columns;
  std::vector<double> values;  ///< rows × columns
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
};

/// One tick of one agent as the recorder sees it (references, nothing copied).
struct AgentTick {
  const Vec& x;                        ///< true state (dim n)
  const Vec& v;                        ///< command applied over the next period (dim m, the input dimension)
  bool inside;                         ///< true state in F at this tick
  const supervisor::Status& status;    ///< the supervisor's status after this tick's Step
  const TrueErrors& errors;            ///< CalcTrueErrors of this tick
};

/// The agent columns, each listed once: `columns.Scalar(name, value)` or
/// `columns.Vector(name, value)` (name_0 .. name_{n-1}), where value maps an
/// AgentTick to a double or to a Vec of dim n, or `columns.Input(name, value)`
/// for a Vec of the input dimension m (name_0 .. name_{m-1}; m = n for the
/// holonomic agents of chapters 3 and 4, 2 for chapter 2's unicycle). The supervisor's Status is read
/// here (and in design_facts.hpp) only.
template <class Columns>
[[gnu::always_inline]] inline void ListAgentColumns(Columns& columns) {  // inlined: the recorder calls it per tick
  using supervisor::Mode;
  columns.Vector("x", [](const AgentTick& a) -> const Vec& { return a.x; });
  columns.Vector("x_hat", [](const AgentTick& a) -> const Vec& { return a.status.x_hat; });
  columns.Vector("x_sigma", [](const AgentTick& a) -> const Vec& { return a.status.x_sigma; });
  columns.Input("v", [](const AgentTick& a) -> const Vec& { return a.v; });
  columns.Scalar("mode", [](const AgentTick& a) { return static_cast<double>(a.status.mode == Mode::kDenied); });
  columns.Scalar("inside", [](const AgentTick& a) { return static_cast<double>(a.inside); });
  columns.Scalar("phase", [](const AgentTick& a) { return static_cast<double>(a.status.phase); });
  columns.Scalar("cycle", [](const AgentTick& a) { return static_cast<double>(a.status.cycle); });
  columns.Scalar("e", [](const AgentTick& a) { return a.errors.e; });
  columns.Scalar("e_hat", [](const AgentTick& a) { return a.errors.e_hat; });
  columns.Scalar("e_tilde", [](const AgentTick& a) { return a.errors.e_tilde; });
  columns.Scalar("z", [](const AgentTick& a) { return a.errors.z; });
  columns.Scalar("V", [](const AgentTick& a) { return a.errors.V; });
  columns.Scalar("bounded", [](const AgentTick& a) { return a.errors.bounded; });
  columns.Scalar("bound", [](const AgentTick& a) { return a.status.worst_case_bound; });
  columns.Scalar("budget_left", [](const AgentTick& a) { return a.status.budget_left_s; });
  // Which budget budget_left is (summary.json's "budget_kinds" names each value).
  columns.Scalar("budget_kind", [](const AgentTick& a) { return static_cast<double>(a.status.budget_kind); });
}

/// Where a Recorder with a sink sends its rows: the column names once, then
/// blocks of whole rows in order, then Finish once after the last.
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void Begin(const std::vector<std::string>& columns) = 0;
  /// `rows` rows of `columns` values each, row-major.
  virtual void Rows(const double* values, std::size_t rows, std::size_t columns) = 0;
  virtual void Finish() = 0;
};

class Recorder {
 public:
  /// Rows a Recorder with a sink keeps before it hands them on.
  static constexpr std::size_t kSinkBlockRows = 4096;

  struct Options {
    /// Prepended to every agent column ("relay." gives relay.x_0); empty: the
    /// single-agent names. Not applied to "t", the world's clock.
    std::string prefix;
    /// A "t" column first. A world that assembles one row from several
    /// agents' WriteRow writes t once itself and sets this false.
    bool time_column = true;
    int record_every = 1;  ///< keep tick 0 and then one tick in record_every (>= 1)
    int input_dim = 0;     ///< m, the width of the command columns v_*; 0: the state dimension n
    /// Status::design_values recorded as columns of these names (prefixed),
    /// after the generic ones: DesignInfo::value_names when DesignInfo::record_values.
    std::vector<std::string> values;
    /// When set, the rows go here (RowSink) and TakeTable() returns the columns without rows.
    /// Not owned; it outlives the recorder's last TakeTable().
    RowSink* sink = nullptr;
  };

  /// Agent of state dimension `dim` (1..kMaxStateDim). Throws
  /// InvalidParameter ("dim", "record_every", "input_dim") for a bad
  /// dimension, record_every < 1 or an input dimension outside 0..kMaxStateDim.
  Recorder(int dim, Options options);
  explicit Recorder(int dim) : Recorder(dim, Options{}) {}

  /// Column names: "t" (if time_column), then the prefixed agent columns.
  const std::vector<std::string>& columns() const { return table_.columns; }
  /// Number of agent cells WriteRow writes (columns() less "t").
  std::size_t agent_width() const { return agent_width_; }

  /// Reserves rows for ticks 0..last_tick.
  void Reserve(std::int64_t last_tick);

  /// Called once per tick, in order; appends a row at tick 0 and then every
  /// record_every-th tick.
  [[gnu::always_inline]] void Record(double t, const AgentTick& tick) {  // inlined into the loop, as its columns
    if (--countdown_ != 0) return;
    countdown_ = options_.record_every;
    double* cell = row_.data();
    if (options_.time_column) *cell++ = t;
    PaddedRowWriter writer{{tick, cell, dim_, input_dim_}};  // row_ has the padding's room
    ListAgentColumns(writer);
    writer.cell = WriteValues(tick, writer.cell);
    table_.values.insert(table_.values.end(), row_.data(), writer.cell);
    if (table_.values.size() >= hand_on_at_) HandOn();  // never without a sink
  }

  /// Records this tick if Record() (called first, for the same tick) skipped
  /// it: the last tick of a run that stops early is always in the table.
  void RecordIfSkipped(double t, const AgentTick& tick) {
    if (countdown_ == options_.record_every) return;  // Record() kept it
    countdown_ = 1;
    Record(t, tick);
  }

  /// Writes this agent's agent_width() cells of one row from `cell`; returns one past the last.
  double* WriteRow(const AgentTick& tick, double* cell) const {
    RowWriter writer{tick, cell, dim_, input_dim_};
    ListAgentColumns(writer);
    return WriteValues(tick, writer.cell);
  }

  /// The rows kept (with a sink: those not handed on yet).
  const Table& table() const { return table_; }
  /// True when the rows go to a sink (Options::sink).
  bool streams() const { return options_.sink != nullptr; }
  /// Moves the table out; the recorder is empty afterwards. With a sink, the
  /// rows kept go to it first, then its Finish(): the table has no rows.
  Table TakeTable();

 private:
  struct RowWriter {
    const AgentTick& tick;
    double* cell;
    int dim;
    int input_dim;
    template <class Value>
    void Scalar(const char* /*name*/, Value value) {
      *cell++ = value(tick);
    }
    template <class Value>
    void Vector(const char* /*name*/, Value value) {
      cell = std::copy_n(value(tick).data(), dim, cell);
    }
    template <class Value>
    void Input(const char* /*name*/, Value value) {
      cell = std::copy_n(value(tick).data(), input_dim, cell);
    }
  };
  /// RowWriter for a row with kMaxStateDim cells of room past its end: a Vec
  /// column copies the whole inline storage (a few fixed moves, where a copy
  /// of n entries is a call to memcpy) and the next column overwrites the
  /// entries past n, as CopyVec does.
  struct PaddedRowWriter : RowWriter {
    template <class Value>
    void Vector(const char* /*name*/, Value value) {
      CopyStorage(value(tick), dim);
    }
    template <class Value>
    void Input(const char* /*name*/, Value value) {
      CopyStorage(value(tick), input_dim);
    }
    void CopyStorage(const Vec& v, int n) {
      static_assert(Vec::MaxSizeAtCompileTime == kMaxStateDim);
      std::memcpy(cell, v.data(), sizeof(double) * kMaxStateDim);
      cell += n;
    }
  };

  /// Hands the rows kept to the sink.
  void HandOn();
  /// The design values' cells (Options::values), after ListAgentColumns's.
  double* WriteValues(const AgentTick& tick, double* cell) const {
    for (std::size_t i = 0; i < value_count_; ++i) *cell++ = tick.status.design_values[i];
    return cell;
  }

  int dim_;
  int input_dim_;
  Options options_;
  std::size_t hand_on_at_ = static_cast<std::size_t>(-1);  ///< values kept when the rows go to the sink
  bool sink_finished_ = false;
  std::size_t value_count_ = 0;  ///< Options::values.size()
  std::size_t agent_width_ = 0;
  long countdown_ = 1;  ///< tick 0 is recorded
  std::vector<double> row_;
  Table table_;
};

}  // namespace dwell::sim
