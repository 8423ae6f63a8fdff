// libFuzzer target: the scenario parser must answer any input with a Scenario or a ScenarioError,
// never a crash, a hang, undefined behaviour or another exception.
// Build and run: make fuzz (FUZZ_SECONDS=60 by default); crashes found become regression tests.
#include <cstddef>
#include <cstdint>
#include <string>

#include "castaway/scenario/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const castaway::Scenario s = castaway::parse_scenario(text, "fuzz.yaml");
    (void)s;
  } catch (const castaway::ScenarioError&) {
    // the expected answer to bad input
  }
  return 0;
}
