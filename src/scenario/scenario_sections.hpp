#pragma once
// The scenario loader's shared pieces (internal to src/scenario): the sections
// every design reads the same way (timing, sensor, odometry, output,
// disturbance) and the helpers that read a section of field descriptions,
// record it as run metadata and name the key at fault when a constructor
// refuses a value. scenario.cpp reads the holonomic designs (chapters 3, 4),
// chapter2_scenario.cpp chapter 2's unicycle, chapter5_scenario.cpp the
// chapter 5 relay.

#include <fmt/format.h>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "dwell/error.hpp"
#include "dwell/scenario/scenario.hpp"
#include "dwell/scenario/yaml_reader.hpp"
#include "dwell/sim/disturbance.hpp"
#include "dwell/sim/simulation.hpp"
#include "field_archive.hpp"

namespace dwell::scenario::detail {

// The sections whose keys are field descriptions (config_field.hpp), in reading
// order. One description drives YAML reading, the run metadata and the tables
// of docs/SCENARIOS.md (KeyTables); the struct's values when visited are the defaults.

/// timing: the control period and the true plant's integrator.
template <class Archive>
void SerializeTiming(Archive& a, sim::SimulationConfig& c) {
  a.In("SimulationConfig").Visit(MakeField("control_period_s", &c.control_period_s).Required().Rule("> 0").Meaning(
      "controller and estimator tick (sampled-data software)"));
  c.plant.Serialize(&a.In("PlantSettings"));
}

template <class Archive>
void SerializeSensor(Archive& a, sim::SensorConfig& c) {
  c.Serialize(&a.In("SensorConfig"));
}

template <class Archive>
void SerializeOdometry(Archive& a, sim::OdometryConfig& c) {
  c.Serialize(&a.In("OdometryConfig"));
}

/// output: what the run directory keeps.
template <class Archive>
void SerializeOutput(Archive& a, sim::SimulationConfig& c) {
  a.In("SimulationConfig").Visit(MakeField("record_every", &c.record_every).Rule(">= 1").Meaning(
      "keep every k-th tick in timeseries.csv; metrics always use every tick"));
}

/// Reads a section of field descriptions from `reader` and rejects its unknown keys.
template <class Describe>
void ReadSection(YamlReader reader, int dim, Describe&& describe) {
  YamlArchive archive(reader, dim);
  describe(archive);
  reader.RejectUnknownKeys();
}

/// The section's values as JSON (the run metadata).
template <class Describe>
nlohmann::json SectionJson(Describe&& describe) {
  nlohmann::json out = nlohmann::json::object();
  JsonArchive archive(out);
  describe(archive);
  return out;
}


/// Runs `build`; a std::invalid_argument from a constructor becomes an error
/// at `key` of `reader` (file and line).
template <class F>
auto Within(YamlReader& reader, const std::string& key, F&& build) {
  try {
    return build();
  } catch (const InvalidParameter& e) {
    const std::string what = e.what();
    if (what.find(reader.file() + ":") == 0) throw;
    reader.Fail(key, fmt::format("{}: {}", reader.Dotted(key), what));
  } catch (const std::invalid_argument& e) {
    reader.Fail(key, fmt::format("{}: {}", reader.Dotted(key), e.what()));
  }
}

/// disturbance: the draw of d, per component (n of them), held `period_s`
/// (auto: the control period).
sim::DisturbanceConfig ReadDisturbance(YamlReader r, int n, double control_period_s);

/// Chapter 2's unicycle (design: chapter2): everything after the name and
/// the description, read from `r` into `s`.
void ParseChapter2(YamlReader& r, Scenario& s);
/// KeyTables' entries for chapter 2's sections read from field descriptions.
std::vector<std::pair<std::string, std::string>> Chapter2KeyTables();

/// The holonomic designs' region and path sections (scenario.cpp), for the relay.
regions::ShapedRegionPtr ReadRegionSection(YamlReader r, int n, nlohmann::json& geometry);
planning::PathPtr ReadPathSection(YamlReader r, int n, nlohmann::json& geometry);
/// summary.json's "region": the description, the geometry and the inscribed ball.
nlohmann::json RegionMetadata(const regions::ShapedRegion& region, const nlohmann::json& geometry);

/// The chapter 5 relay (design: chapter5-relay): everything after the name and
/// the description, read from `r` into `s` (chapter5_scenario.cpp).
void ParseChapter5(YamlReader& r, Scenario& s);
/// KeyTables' entries for the relay's sections read from field descriptions.
std::vector<std::pair<std::string, std::string>> Chapter5KeyTables();

}  // namespace dwell::scenario::detail
