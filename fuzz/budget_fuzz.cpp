// libFuzzer target: the budget file of `dwell budget --config FILE`
// ('condition: NAME' and its parameters) and the theory layer's budget for it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "budget_command.hpp"
#include "fuzz_contract.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  dwell::fuzz::ExpectTakenOrOneLineRefusal([&] { (void)dwell::cli::BudgetFromYaml(text, "fuzz.yaml"); });
  return 0;
}
