/// include/dwell/scenario/sweep.hpp: Monte-Carlo sweeps. A sample is the pure
/// function (spec, index) -> SampleRow and FormatRow is the one place a row
/// becomes text, so the Python package builds the results table from
/// run_sample + format_row on any executor (local threads, Dask workers) and
/// gets the bytes `dwell sweep` writes. run_sample and run_sweep release the GIL
/// and stop on Ctrl-C (KeyboardInterrupt) or a cancelled CancelToken (interrupt.hpp).

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "common.hpp"
#include "interrupt.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/scenario/sweep.hpp"

namespace dwell::python {

using namespace pybind11::literals;

namespace {

using scenario::GridAxis;
using scenario::SweepSpec;

py::tuple SpecState(const SweepSpec& s) {
  py::list grid;
  for (const auto& a : s.grid) grid.append(py::make_tuple(a.key, a.values));
  return py::make_tuple(s.scenario, s.overrides, grid, s.samples_per_point, s.master_seed);
}

SweepSpec SpecFromState(const py::tuple& t) {
  if (t.size() != 5) throw std::runtime_error("SweepSpec: invalid pickled state");
  SweepSpec s;
  s.scenario = t[0].cast<std::string>();
  s.overrides = t[1].cast<std::vector<std::string>>();
  for (const auto& axis : t[2].cast<py::list>()) {
    const auto pair = axis.cast<py::tuple>();
    s.grid.push_back(GridAxis{pair[0].cast<std::string>(), pair[1].cast<std::vector<std::string>>()});
  }
  s.samples_per_point = t[3].cast<std::size_t>();
  s.master_seed = t[4].cast<std::uint64_t>();
  return s;
}

/// A read-only attribute per column of `columns` (the table's one list of columns).
template <class Class, class Columns>
void DefColumns(Class& cls, const Columns& columns) {
  for (const auto& column : columns) {
    std::visit([&](auto member) { cls.def_readonly(column.name, member, column.doc); }, column.member);
  }
}

void RequireIndex(const SweepSpec& spec, std::size_t index) {
  const std::size_t n = scenario::SampleCount(spec);
  if (index >= n) {
    throw py::index_error("sample index " + std::to_string(index) + " out of range: the sweep has " +
                          std::to_string(n) + " samples");
  }
}

}  // namespace

void InitSweep(py::module_& m) {
  using namespace dwell::scenario;

  py::class_<GridAxis> axis(m, "GridAxis", "One grid axis: a scenario key and its values (YAML text each).");
  axis.def(py::init([](std::string key, std::vector<std::string> values) { return GridAxis{std::move(key), std::move(values)}; }),
           "key"_a, "values"_a)
      .def_readwrite("key", &GridAxis::key)
      .def_readwrite("values", &GridAxis::values);
  DefFieldRepr(axis, {"key", "values"});
  m.def("parse_grid_axis", &ParseGridAxis, "text"_a,
        "'key=v1,v2,...' as `dwell sweep --grid`; commas inside [...] or {...} do not split.");

  py::class_<SweepSpec> spec(m, "SweepSpec",
                             "What a sweep computes: scenario, overrides for every sample, grid axes, samples per\n"
                             "grid point, master seed. Sample i is replicate i % samples_per_point of grid point\n"
                             "i // samples_per_point (last axis fastest); its seed is sample_seed(master_seed, i).");
  spec.def_readwrite("scenario", &SweepSpec::scenario, "built-in name or YAML path")
      .def_readwrite("overrides", &SweepSpec::overrides, "'key=value' applied to every sample ('seed' not allowed)")
      .def_readwrite("grid", &SweepSpec::grid)
      .def_readwrite("samples_per_point", &SweepSpec::samples_per_point)
      .def_readwrite("master_seed", &SweepSpec::master_seed)
      .def(py::pickle(&SpecState, &SpecFromState));
  DefKeywordInit(spec, {"scenario", "overrides", "grid", "samples_per_point", "master_seed"});
  DefFieldRepr(spec, {"scenario", "overrides", "grid", "samples_per_point", "master_seed"});

  m.def("validate_spec", &ValidateSpec, "spec"_a,
        "InvalidParameter naming the field when the spec is malformed (does not load the scenario).");
  m.def(
      "check_spec", &CheckSweep, "spec"_a,
      "validate_spec, then loads every grid point's scenario once and checks the size of its runs (as run_sweep\n"
      "does before any sample runs),\n"
      "so a bad scenario, key or value raises here, in the caller, not on a worker.");
  m.def("grid_point_count", &GridPointCount, "spec"_a);
  m.def("sample_count", &SampleCount, "spec"_a, "grid points x samples_per_point");
  m.def(
      "grid_point_of",
      [](const SweepSpec& s, std::size_t index) {
        RequireIndex(s, index);
        return GridPointOf(s, index);
      },
      "spec"_a, "index"_a);
  m.def(
      "grid_values",
      [](const SweepSpec& s, std::size_t point) {
        if (point >= GridPointCount(s)) throw py::index_error("grid point " + std::to_string(point) + " out of range");
        return GridValues(s, point);
      },
      "spec"_a, "point"_a);
  m.def("sample_seed", &SampleSeed, "master_seed"_a, "index"_a,
        "Seed of sample `index`: SplitMix64 of the master seed and the index, each salted by its position\n"
        "(an ordered pair: (m, i) and (i, m) differ).");
  m.def(
      "sample_overrides",
      [](const SweepSpec& s, std::size_t index) {
        RequireIndex(s, index);
        return SampleOverrides(s, index);
      },
      "spec"_a, "index"_a, "spec.overrides, the grid point's 'key=value's, then 'seed=<sample seed>'.");

  py::class_<SampleRow> row(m, "SampleRow", "One result row: sample identity and its metrics.");
  row.def_readonly("index", &SampleRow::index)
      .def_readonly("seed", &SampleRow::seed)
      .def_readonly("grid_point", &SampleRow::grid_point)
      .def_readonly("grid_values", &SampleRow::grid_values);
  DefColumns(row, kSampleMetricColumns);
  row.def("format", &FormatRow, "The row's CSV line (no newline), as results.csv.")
      .def(py::pickle(
          [](const SampleRow& r) { return py::make_tuple(FormatRow(r), r.grid_values.size()); },
          [](const py::tuple& t) { return ParseRow(t[0].cast<std::string>(), t[1].cast<std::size_t>()); }));
  DefFieldRepr(row, {"index", "seed", "grid_point", "cycles", "violations", "peak_over_bound"});

  m.def(
      "run_sample",
      [](const SweepSpec& s, std::size_t index, CancelToken* cancel) {
        RequireIndex(s, index);
        return RunInterruptibly(cancel, [&](const std::atomic<bool>* flag) { return RunSample(s, index, flag); });
      },
      "spec"_a, "index"_a, "cancel"_a = py::none(),
      "Runs sample `index`: loads the scenario with sample_overrides(spec, index) and simulates it. Pure:\n"
      "same arguments, same row, on any thread, process or machine with the same build. GIL released;\n"
      "Ctrl-C raises KeyboardInterrupt, `cancel` (a sim.CancelToken, shared by the samples of a sweep)\n"
      "RuntimeError, at the next tick boundary polled.");
  m.def("format_header", py::overload_cast<const SweepSpec&>(&FormatHeader), "spec"_a,
        "results.csv header (no newline).");
  m.def("format_header", py::overload_cast<const std::vector<std::string>&>(&FormatHeader), "grid_keys"_a);
  m.def("format_row", &FormatRow, "row"_a, "One CSV line (no newline); the single source of a row's text.");
  m.def("parse_row", &ParseRow, "line"_a, "grid_axes"_a, "Inverse of format_row.");

  py::class_<Shard> shard(m, "Shard", "Shard k/N runs the sample indices i with i % N == k - 1.");
  shard.def(py::init([](std::size_t index, std::size_t count) { return Shard{index, count}; }), "index"_a = 0,
            "count"_a = 1, "index is 0-based")
      .def_readwrite("index", &Shard::index)
      .def_readwrite("count", &Shard::count)
      .def("__str__", &Shard::ToString);
  DefFieldRepr(shard, {"index", "count"});
  m.def("parse_shard", &ParseShard, "text"_a, "'k/N' with 1 <= k <= N.");
  m.def("shard_indices", &ShardIndices, "spec"_a, "shard"_a);

  py::class_<PointSummary> point(m, "PointSummary", "Statistics of one grid point over its samples.");
  point.def_readonly("grid_point", &PointSummary::grid_point).def_readonly("grid_values", &PointSummary::grid_values);
  DefColumns(point, kPointSummaryColumns);
  point.def(
      "to_dict",
      [](const PointSummary& p) {
        py::dict out;
        out["grid_point"] = p.grid_point;
        out["grid_values"] = p.grid_values;
        for (const auto& column : kPointSummaryColumns) {
          std::visit([&](auto member) { out[column.name] = p.*member; }, column.member);
        }
        return out;
      },
      "grid_point, grid_values, then the columns of summary.csv in order (kPointSummaryColumns).");
  m.def("summarize", &Summarize, "spec"_a, "rows"_a, "Per grid point statistics of `rows` (sorted by index).");

  py::class_<SweepProgress>(m, "SweepProgress")
      .def_readonly("done", &SweepProgress::done)
      .def_readonly("total", &SweepProgress::total)
      .def_readonly("resumed", &SweepProgress::resumed);
  py::class_<SweepReport>(m, "SweepReport")
      .def_readonly("total", &SweepReport::total)
      .def_readonly("resumed", &SweepReport::resumed)
      .def_readonly("computed", &SweepReport::computed)
      .def_readonly("wall_s", &SweepReport::wall_s)
      .def_readonly("summary", &SweepReport::summary);

  m.def(
      "run_sweep",
      [](const SweepSpec& s, const std::string& directory, std::size_t jobs, const Shard& which,
         const std::optional<py::function>& on_progress, CancelToken* cancel) {
        SweepOptions options;
        options.jobs = jobs;
        options.shard = which;
        if (on_progress) {
          std::shared_ptr<py::function> held(new py::function(*on_progress), [](py::function* p) {
            py::gil_scoped_acquire gil;
            delete p;
          });
          options.on_progress = [held](const SweepProgress& p) {
            py::gil_scoped_acquire gil;
            (*held)(p);
          };
        }
        return RunInterruptibly(cancel, [&](const std::atomic<bool>* flag) {
          options.cancel = flag;
          return RunSweep(s, std::filesystem::path(directory), options);
        });
      },
      "spec"_a, "directory"_a, "jobs"_a = 1, "shard"_a = Shard{}, "on_progress"_a = py::none(),
      "cancel"_a = py::none(),
      "The C++ sweep engine (as `dwell sweep`): runs or resumes `shard` into `directory` on `jobs` threads\n"
      "(results.csv, timings.csv, summary.json/.csv, sweep.json). GIL released. Ctrl-C (KeyboardInterrupt)\n"
      "or `cancel` (a sim.CancelToken; RuntimeError) starts no further sample and stops the running ones:\n"
      "the journal keeps the finished samples, the same call resumes from them.");
  m.def(
      "merge_sweeps",
      [](const std::vector<std::string>& shards, const std::string& output) {
        std::vector<std::filesystem::path> paths(shards.begin(), shards.end());
        py::gil_scoped_release release;
        return MergeSweeps(paths, std::filesystem::path(output));
      },
      "shards"_a, "output"_a, "Merges the finished shard directories of one sweep into `output`.");
}

}  // namespace dwell::python
