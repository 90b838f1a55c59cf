// libFuzzer target: the scene reader on arbitrary bytes. Every input must either parse or be
// refused with flextrack::InputError or std::invalid_argument (the two exceptions the CLI maps
// to "bad input", exit 2); anything else (a crash, a sanitizer report, another exception type,
// a scene that parses to non-finite numbers) is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "flextrack/common/errors.hpp"
#include "flextrack/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const flextrack::Scene scene = flextrack::parseScene(text, "fuzz.json");
    // A parsed scene is a valid one: finite time span in order, positive step.
    if (!(std::isfinite(scene.run.t_start) && std::isfinite(scene.run.t_end) &&
          scene.run.t_end > scene.run.t_start && scene.run.integrator.dt > 0)) {
      std::fprintf(stderr, "fuzz_scene: accepted a scene with a bad time span or step\n");
      std::abort();
    }
  } catch (const flextrack::InputError&) {
  } catch (const std::invalid_argument&) {
  }
  // Any other exception escapes and libFuzzer reports it (uncaught exception = abort).
  return 0;
}
