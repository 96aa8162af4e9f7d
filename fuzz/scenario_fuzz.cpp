// libFuzzer target: the scenario loader, on any text as a scenario file
// (`dwell run FILE`): YAML parsing, every section's keys and rules, the
// design's derived checks. fuzz/README.md says how to run it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "dwell/scenario/scenario.hpp"
#include "fuzz_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dwell::fuzz::ExpectTakenOrOneLineRefusal([&] { (void)dwell::scenario::ParseScenario(text, "fuzz.yaml"); });
  return 0;
}
