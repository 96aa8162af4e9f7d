// libFuzzer target: `--set key=value` overrides on the built-in scenarios
// (`dwell run NAME --set ...`). The first byte picks the built-in, every
// following line is one override.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "dwell/scenario/scenario.hpp"
#include "fuzz_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto builtins = dwell::scenario::BuiltinScenarios();
  const auto& scenario = builtins[data[0] % builtins.size()];
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  std::vector<std::string> overrides;
  for (std::size_t begin = 0; begin <= rest.size();) {
    const std::size_t end = std::min(rest.find('\n', begin), rest.size());
    overrides.emplace_back(rest.substr(begin, end - begin));
    begin = end + 1;
  }
  dwell::fuzz::ExpectTakenOrOneLineRefusal([&] {
    (void)dwell::scenario::ParseScenario(std::string(scenario.text), std::string(scenario.name), overrides);
  });
  return 0;
}
