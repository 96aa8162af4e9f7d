#include "bag_export.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>

#include "bridge.hpp"

namespace dwell::ros_bridge {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Splits a CSV line (dwell run writes no quoted cells) into `cells`, reusing their storage.
void SplitCsv(const std::string& line, std::vector<std::string>& cells) {
  std::size_t n = 0, begin = 0;
  while (true) {
    const std::size_t end = std::min(line.find(',', begin), line.size());
    if (n == cells.size()) cells.emplace_back();
    cells[n++].assign(line, begin, end - begin);
    if (end == line.size()) break;
    begin = end + 1;
  }
  cells.resize(n);
}

std::optional<double> ParseNumber(const std::string& text) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ExportError(fmt::format("cannot read '{}'", file.string()));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string TrimCr(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

/// The position axis (0..2) a pose field is, or -1 for the yaw.
int AxisOf(PoseField f) {
  switch (f) {
    case PoseField::kPositionX: return 0;
    case PoseField::kPositionY: return 1;
    case PoseField::kPositionZ: return 2;
    case PoseField::kYaw: return -1;
  }
  return -1;
}

}  // namespace

struct RunReader::Impl {
  BagExportOptions options;
  fs::path timeseries_path;
  std::ifstream timeseries;
  std::int64_t line_number = 1;  // the header
  std::string line;
  std::vector<std::string> cells;
  std::vector<std::string> header;

  std::string scenario, status_name, design, command_frame;
  int dim = 0, input_dim = 0;
  std::vector<PoseField> state_fields;
  std::vector<TwistField> command_fields;
  std::vector<std::string> state_field_names, command_field_names;
  std::vector<std::string> phase_names, kind_names;
  double upper_bound = 0.0, threshold = 0.0;
  std::string upper_bound_text, threshold_text;
  std::int64_t offset_ns = 0;
  KeyValues metadata;
  std::vector<RegionMarker> markers;
  std::vector<CycleRecord> cycles;
  std::vector<std::string> notes;

  // Column indices.
  std::size_t col_t = 0, col_mode = 0, col_phase = 0, col_cycle = 0, col_budget_left = 0, col_budget_kind = 0,
              col_bounded = 0, col_bound = 0;
  std::vector<std::size_t> col_x, col_x_hat, col_x_sigma, col_v;
  /// The scalar columns shown in the status under their CSV names (inside, e, e_hat, ..., design values).
  std::vector<std::size_t> col_other;
  std::optional<double> previous_t;

  std::size_t Column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      throw ExportError(fmt::format("'{}': no column '{}'; expected the columns of a run of dwell run (state_dim {} "
                                    "in summary.json)",
                                    timeseries_path.string(), name, dim));
    }
    return static_cast<std::size_t>(it - header.begin());
  }
  std::vector<std::size_t> VectorColumns(const std::string& name, int n) const {
    std::vector<std::size_t> out;
    for (int i = 0; i < n; ++i) out.push_back(Column(fmt::format("{}_{}", name, i)));
    return out;
  }

  void ReadSummary(const fs::path& dir);
  void ReadHeader();
  void MakeMarkers(const json& region, const fs::path& summary_path);
  void AddRegionMarker(const json& geometry, int& id, const std::string& where);
  void ReadCycles(const fs::path& dir);
  std::int64_t Stamp(double t_s) const { return offset_ns + static_cast<std::int64_t>(std::llround(t_s * 1e9)); }
};

void RunReader::Impl::ReadSummary(const fs::path& dir) {
  const fs::path summary_path = dir / "summary.json";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw ExportError(fmt::format("'{}' is not a run directory: {}; expected a directory written by dwell run",
                                  dir.string(), fs::exists(dir, ec) ? "not a directory" : "no such directory"));
  }
  if (!fs::is_regular_file(summary_path, ec)) {
    throw ExportError(fmt::format("'{}' is not a run directory: no summary.json; expected a directory written by "
                                  "dwell run",
                                  dir.string()));
  }
  json s;
  try {
    s = json::parse(ReadText(summary_path));
  } catch (const json::exception& e) {
    throw ExportError(fmt::format("'{}': not valid JSON ({})", summary_path.string(), e.what()));
  }
  const auto need = [&](const char* key) -> const json& {
    if (!s.is_object() || !s.contains(key)) {
      throw ExportError(fmt::format("'{}': no key '{}'; expected the summary of a run of dwell run{}",
                                    summary_path.string(), key,
                                    s.is_object() && s.contains("samples") ? " (this is a sweep's)" : ""));
    }
    return s[key];
  };
  try {
    scenario = need("scenario").get<std::string>();
    design = need("design").get<std::string>();
    dim = need("state_dim").get<int>();
    const json& files = need("files");
    if (files.value("timeseries", "") != "timeseries.csv") {
      throw ExportError(fmt::format("'{}': files.timeseries = {}; expected \"timeseries.csv\" (a run's, not a "
                                    "sweep's or a multi-agent world's)",
                                    summary_path.string(), files.contains("timeseries") ? files["timeseries"].dump() : "none"));
    }
    for (const auto& p : need("phases")) phase_names.push_back(p.get<std::string>());
    for (const auto& k : need("budget_kinds")) kind_names.push_back(k.get<std::string>());
    upper_bound = need("upper_bound").get<double>();
    threshold = need("threshold").get<double>();
    upper_bound_text = fmt::format("{:.17g}", upper_bound);
    threshold_text = fmt::format("{:.17g}", threshold);
    metadata.emplace_back("scenario", scenario);
    metadata.emplace_back("design", design);
    for (const char* key : {"seed", "condition", "theorem", "description", "state_dim", "control_period_s",
                            "duration_s", "upper_bound", "threshold", "bounded_quantity", "threshold_quantity",
                            "dwell_version", "source_commit", "scenario_sha256"}) {
      if (!s.contains(key)) continue;
      const json& v = s[key];
      metadata.emplace_back(key, v.is_string() ? v.get<std::string>() : v.dump());
    }
    if (s.contains("region")) MakeMarkers(s["region"], summary_path);
  } catch (const json::exception& e) {
    throw ExportError(fmt::format("'{}': unexpected value ({})", summary_path.string(), e.what()));
  }
  if (dim < 1 || dim > 4) {
    throw ExportError(fmt::format("'{}': state_dim = {}; expected 1 to 4 (a pose holds position.x, position.y, "
                                  "position.z and a yaw)",
                                  summary_path.string(), dim));
  }
}

void RunReader::Impl::AddRegionMarker(const json& geometry, int& id, const std::string& where) {
  const std::string type = geometry.value("type", "");
  const auto axes_of = [&](const std::vector<int>& components) -> std::optional<std::vector<int>> {
    std::vector<int> axes;
    for (int c : components) {
      if (c < 0 || c >= static_cast<int>(state_fields.size())) return std::nullopt;
      const int axis = AxisOf(state_fields[static_cast<std::size_t>(c)]);
      if (axis < 0) return std::nullopt;
      axes.push_back(axis);
    }
    return axes;
  };
  const auto not_drawn = [&](const std::string& why) {
    notes.push_back(fmt::format("the feedback region{} is not drawn: {}", where, why));
  };
  if (type == "disc") {
    const auto components = geometry.at("components").get<std::vector<int>>();
    const auto center = geometry.at("center").get<std::vector<double>>();
    const double radius = geometry.at("radius").get<double>();
    const auto axes = axes_of(components);
    if (!axes) {
      not_drawn(fmt::format("its components {} are not all positions (state fields [{}])", components,
                            fmt::join(state_field_names, ", ")));
      return;
    }
    RegionMarker m;
    m.ns = "feedback_region";
    m.id = id++;
    if (axes->size() == 3) {  // a ball: a sphere
      m.shape = RegionMarker::Shape::kSphere;
      for (std::size_t i = 0; i < 3; ++i) m.center[static_cast<std::size_t>((*axes)[i])] = center[i];
      m.diameter = 2.0 * radius;
    } else if (axes->size() == 2) {  // a disc: its circle, 72 segments
      constexpr int kSegments = 72;
      for (int k = 0; k <= kSegments; ++k) {
        const double a = 2.0 * std::numbers::pi * (k % kSegments) / kSegments;
        std::array<double, 3> p{};
        p[static_cast<std::size_t>((*axes)[0])] = center[0] + radius * std::cos(a);
        p[static_cast<std::size_t>((*axes)[1])] = center[1] + radius * std::sin(a);
        m.points.push_back(p);
      }
    } else if (axes->size() == 1) {  // an interval: its segment
      for (double sign : {-1.0, 1.0}) {
        std::array<double, 3> p{};
        p[static_cast<std::size_t>((*axes)[0])] = center[0] + sign * radius;
        m.points.push_back(p);
      }
    } else {
      not_drawn(fmt::format("a disc on {} components", components.size()));
      return;
    }
    markers.push_back(std::move(m));
  } else if (type == "polygon") {
    const auto components = geometry.at("components").get<std::vector<int>>();
    const auto vertices = geometry.at("vertices").get<std::vector<std::array<double, 2>>>();
    const auto axes = axes_of(components);
    if (!axes || axes->size() != 2) {
      not_drawn(fmt::format("its components {} are not two positions (state fields [{}])", components,
                            fmt::join(state_field_names, ", ")));
      return;
    }
    RegionMarker m;
    m.ns = "feedback_region";
    m.id = id++;
    for (std::size_t k = 0; k <= vertices.size(); ++k) {
      const auto& v = vertices[k % vertices.size()];
      std::array<double, 3> p{};
      p[static_cast<std::size_t>((*axes)[0])] = v[0];
      p[static_cast<std::size_t>((*axes)[1])] = v[1];
      m.points.push_back(p);
    }
    markers.push_back(std::move(m));
  } else if (type == "union") {
    int member = 0;
    for (const json& g : geometry.at("members")) AddRegionMarker(g, id, fmt::format("{} (member {})", where, member++));
  } else if (type == "field_of_view") {
    // Chapter 2: F is where the landmark is in the camera's view, a set of
    // poses (x, y, θ), not of positions: the landmark is drawn.
    RegionMarker m;
    m.shape = RegionMarker::Shape::kSphere;
    m.ns = "landmark";
    m.id = id++;
    m.center = {geometry.at("landmark_x_m").get<double>(), geometry.at("landmark_y_m").get<double>(), 0.0};
    m.diameter = 0.1;
    markers.push_back(m);
    notes.push_back("the feedback region is the camera's view of the landmark (it depends on the heading): the "
                    "landmark is drawn, the status's 'inside' says when it is in view");
  } else {
    not_drawn(fmt::format("type '{}' has no marker", type));
  }
}

void RunReader::Impl::MakeMarkers(const json& region, const fs::path& summary_path) {
  if (!region.contains("geometry")) {
    notes.push_back(fmt::format("'{}' has no region.geometry: the feedback region is not drawn", summary_path.string()));
    return;
  }
  int id = 0;
  AddRegionMarker(region["geometry"], id, "");
}

void RunReader::Impl::ReadHeader() {
  std::error_code ec;
  if (!fs::is_regular_file(timeseries_path, ec)) {
    throw ExportError(fmt::format("'{}' is not a run directory: no timeseries.csv; expected a directory written by "
                                  "dwell run",
                                  timeseries_path.parent_path().string()));
  }
  timeseries.open(timeseries_path, std::ios::binary);
  if (!timeseries || !std::getline(timeseries, line)) {
    throw ExportError(fmt::format("'{}': cannot read its header line", timeseries_path.string()));
  }
  SplitCsv(TrimCr(line), header);
  col_t = Column("t");
  col_x = VectorColumns("x", dim);
  col_x_hat = VectorColumns("x_hat", dim);
  col_x_sigma = VectorColumns("x_sigma", dim);
  while (Column("v_0") + static_cast<std::size_t>(input_dim) < header.size() &&
         header[Column("v_0") + static_cast<std::size_t>(input_dim)] == fmt::format("v_{}", input_dim)) {
    ++input_dim;
  }
  col_v = VectorColumns("v", input_dim);
  col_mode = Column("mode");
  col_phase = Column("phase");
  col_cycle = Column("cycle");
  col_budget_left = Column("budget_left");
  col_budget_kind = Column("budget_kind");
  col_bounded = Column("bounded");
  col_bound = Column("bound");
  const std::vector<std::size_t> named{col_t, col_mode, col_phase, col_cycle, col_budget_left, col_budget_kind,
                                       col_bounded, col_bound};
  for (std::size_t c = 0; c < header.size(); ++c) {
    const auto used = [&](const std::vector<std::size_t>& cols) { return std::find(cols.begin(), cols.end(), c) != cols.end(); };
    if (used(named) || used(col_x) || used(col_x_hat) || used(col_x_sigma) || used(col_v)) continue;
    col_other.push_back(c);
  }
}

void RunReader::Impl::ReadCycles(const fs::path& dir) {
  const fs::path path = dir / "cycles.csv";
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw ExportError(fmt::format("'{}' is not a run directory: no cycles.csv; expected a directory written by dwell "
                                  "run",
                                  dir.string()));
  }
  std::ifstream in(path, std::ios::binary);
  std::string text;
  std::vector<std::string> names, row;
  if (!std::getline(in, text)) throw ExportError(fmt::format("'{}': cannot read its header line", path.string()));
  SplitCsv(TrimCr(text), names);
  std::int64_t n = 1;
  while (std::getline(in, text)) {
    ++n;
    if (TrimCr(text).empty()) continue;
    SplitCsv(TrimCr(text), row);
    if (row.size() != names.size()) {
      throw ExportError(fmt::format("'{}' line {}: {} values; expected {} (its header's)", path.string(), n, row.size(),
                                    names.size()));
    }
    CycleRecord c;
    double last = 0.0;
    for (std::size_t i = 0; i < names.size(); ++i) {
      c.values.emplace_back(names[i], row[i]);
      if (names[i] == "inside_start_s" || names[i] == "exit_s" || names[i] == "entry_s") {
        const std::optional<double> t = ParseNumber(row[i]);
        if (!t) {
          throw ExportError(fmt::format("'{}' line {}: {} = '{}'; expected a number", path.string(), n, names[i], row[i]));
        }
        if (std::isfinite(*t) && *t >= 0.0) last = std::max(last, *t);  // -1: did not happen
      }
    }
    c.stamp_ns = Stamp(last);
    cycles.push_back(std::move(c));
  }
}

RunReader::RunReader(const BagExportOptions& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  if (!(std::isfinite(options.time_offset_s) && options.time_offset_s > 0.0)) {
    throw ExportError(fmt::format("--time-offset = {}; expected a number > 0 (a bag holds no message at time 0)",
                                  options.time_offset_s));
  }
  m.offset_ns = static_cast<std::int64_t>(std::llround(options.time_offset_s * 1e9));
  const fs::path dir(options.run_dir);
  m.timeseries_path = dir / "timeseries.csv";
  // The state map first: the region's markers need it. The summary's dimension is
  // read twice (cheap) so that a bad field list is named against it.
  {
    std::error_code ec;
    if (fs::is_regular_file(dir / "summary.json", ec)) {
      try {
        const json s = json::parse(ReadText(dir / "summary.json"));
        m.dim = s.value("state_dim", 0);
        m.design = s.value("design", "");
      } catch (const json::exception&) {
        // ReadSummary names it
      }
    }
  }
  if (m.dim >= 1 && m.dim <= 4) {
    m.state_fields = ParseStateFields(StateFieldsOr(options.state_fields, m.design), m.dim, "--state-fields");
  }
  m.ReadSummary(dir);
  m.ReadHeader();
  m.command_fields =
      ParseCommandFields(CommandFieldsOr(options.command_fields, m.design), m.input_dim, "--command-fields");
  for (PoseField f : m.state_fields) m.state_field_names.push_back(ToString(f));
  for (TwistField f : m.command_fields) m.command_field_names.push_back(ToString(f));
  m.ReadCycles(dir);
  m.status_name = "dwell: " + m.scenario;
  // The unicycle's (v, ω) is a body-frame twist (2-3); the holonomic designs' v a world-frame velocity.
  m.command_frame = m.design == "chapter2" ? options.body_frame : options.world_frame;
}

RunReader::~RunReader() = default;

bool RunReader::Next(RunTick& tick) {
  Impl& m = *impl_;
  while (true) {
    if (!std::getline(m.timeseries, m.line)) {
      if (m.timeseries.bad()) throw ExportError(fmt::format("'{}': read error", m.timeseries_path.string()));
      return false;
    }
    ++m.line_number;
    if (!m.line.empty() && m.line.back() == '\r') m.line.pop_back();
    if (!m.line.empty()) break;
  }
  SplitCsv(m.line, m.cells);
  if (m.cells.size() != m.header.size()) {
    throw ExportError(fmt::format("'{}' line {}: {} values; expected {} (its header's)", m.timeseries_path.string(),
                                  m.line_number, m.cells.size(), m.header.size()));
  }
  const auto number = [&](std::size_t c) {
    const std::optional<double> v = ParseNumber(m.cells[c]);
    if (!v) {
      throw ExportError(fmt::format("'{}' line {}: {} = '{}'; expected a number", m.timeseries_path.string(),
                                    m.line_number, m.header[c], m.cells[c]));
    }
    return *v;
  };
  const auto vec = [&](const std::vector<std::size_t>& cols) {
    Vec v(static_cast<Eigen::Index>(cols.size()));
    for (std::size_t i = 0; i < cols.size(); ++i) v[static_cast<Eigen::Index>(i)] = number(cols[i]);
    return v;
  };
  const double t = number(m.col_t);
  if (!std::isfinite(t) || t < 0.0 || (m.previous_t && t <= *m.previous_t)) {
    throw ExportError(fmt::format("'{}' line {}: t = '{}'; expected a finite time >= 0, later than the row before",
                                  m.timeseries_path.string(), m.line_number, m.cells[m.col_t]));
  }
  m.previous_t = t;
  tick.stamp_ns = m.Stamp(t);
  tick.truth = PoseOf(vec(m.col_x), m.state_fields, tick.stamp_ns, m.options.world_frame);
  tick.estimate = PoseOf(vec(m.col_x_hat), m.state_fields, tick.stamp_ns, m.options.world_frame);
  tick.x_sigma = PoseOf(vec(m.col_x_sigma), m.state_fields, tick.stamp_ns, m.options.world_frame);
  tick.command = TwistOf(vec(m.col_v), m.command_fields);

  // Names of the coded columns (summary.json's lists).
  const auto name_of = [&](std::size_t c, const std::vector<std::string>& names, const char* list) -> const std::string& {
    const double v = number(c);
    if (!(v >= 0.0 && v < static_cast<double>(names.size()) && v == std::floor(v))) {
      throw ExportError(fmt::format("'{}' line {}: {} = '{}'; expected an index into summary.json's {} (0..{})",
                                    m.timeseries_path.string(), m.line_number, m.header[c], m.cells[c], list,
                                    names.size() - 1));
    }
    return names[static_cast<std::size_t>(v)];
  };
  const std::string& phase = name_of(m.col_phase, m.phase_names, "phases");
  const std::string& kind = name_of(m.col_budget_kind, m.kind_names, "budget_kinds");
  const double mode = number(m.col_mode);
  if (mode != 0.0 && mode != 1.0) {
    throw ExportError(fmt::format("'{}' line {}: mode = '{}'; expected 0 (feedback) or 1 (denied)",
                                  m.timeseries_path.string(), m.line_number, m.cells[m.col_mode]));
  }

  // The headline as dwell_node's (RunningHeadline), from the columns that say it.
  supervisor::Status s;
  s.mode = mode == 1.0 ? supervisor::Mode::kDenied : supervisor::Mode::kFeedback;
  s.budget_kind = kind == "max_dwell_left" ? supervisor::BudgetKind::kMaxDwellLeft : supervisor::BudgetKind::kMinDwellLeft;
  s.budget_left_s = number(m.col_budget_left);
  s.late = s.budget_kind == supervisor::BudgetKind::kMaxDwellLeft && s.budget_left_s < 0.0;  // as BudgetClock
  s.phase = static_cast<planning::SwitchingPhase>(static_cast<int>(number(m.col_phase)));
  s.worst_case_bound = number(m.col_bound);
  s.upper_bound = m.upper_bound;
  const StatusHeadline h = RunningHeadline(s);
  tick.level = h.level;
  tick.message = h.message;

  // Keys once, values in place.
  const std::size_t n_values = 10 + m.col_other.size();
  if (tick.values.size() != n_values) {
    tick.values.clear();
    for (const char* key : {"t_s", "mode", "phase", "cycle", "budget_kind", "budget_left_s", "bounded_value",
                            "worst_case_bound", "upper_bound", "threshold"}) {
      tick.values.emplace_back(key, "");
    }
    for (std::size_t c : m.col_other) tick.values.emplace_back(m.header[c], "");
  }
  std::size_t i = 0;
  tick.values[i++].second = m.cells[m.col_t];
  tick.values[i++].second = supervisor::ToString(s.mode);
  tick.values[i++].second = phase;
  tick.values[i++].second = m.cells[m.col_cycle];
  tick.values[i++].second = kind;
  tick.values[i++].second = m.cells[m.col_budget_left];
  tick.values[i++].second = m.cells[m.col_bounded];
  tick.values[i++].second = m.cells[m.col_bound];
  tick.values[i++].second = m.upper_bound_text;
  tick.values[i++].second = m.threshold_text;
  for (std::size_t c : m.col_other) tick.values[i++].second = m.cells[c];
  return true;
}

const std::string& RunReader::scenario() const { return impl_->scenario; }
const std::string& RunReader::status_name() const { return impl_->status_name; }
const std::string& RunReader::design() const { return impl_->design; }
const std::string& RunReader::command_frame() const { return impl_->command_frame; }
const KeyValues& RunReader::metadata() const { return impl_->metadata; }
const std::vector<RegionMarker>& RunReader::region_markers() const { return impl_->markers; }
const std::vector<CycleRecord>& RunReader::cycles() const { return impl_->cycles; }
const std::vector<std::string>& RunReader::notes() const { return impl_->notes; }
std::int64_t RunReader::start_stamp_ns() const { return impl_->offset_ns; }
const std::vector<std::string>& RunReader::state_fields() const { return impl_->state_field_names; }
const std::vector<std::string>& RunReader::command_fields() const { return impl_->command_field_names; }

}  // namespace dwell::ros_bridge
