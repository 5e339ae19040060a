// libFuzzer target over what sedonset reads from users and from disk (issue #16): the
// config parser and validator (parse → validate → plan), the bed-file reader and the
// checkpoint reader. The first byte chooses: even, the rest is a config (TOML); 1 or 3
// (mod 8), a bed file (extended XYZ) read against a fixed 2D or 3D plan; 5 or 7, an
// engine state loaded into that plan's engine, either a whole checkpoint file (header
// and checksum checked) or its fields alone (so that mutations reach the field reader
// and the engine's own checks, past the checksum). Bad input must come back as error messages or a
// std::runtime_error naming the problem; anything else (another exception, a crash, a
// sanitizer report) is a finding. `make test` runs it on fuzz/corpus (docs/TESTING.md).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "core/engine.hpp"
#include "io/bed_file.hpp"
#include "io/checkpoint.hpp"
#include "io/run_plan.hpp"

namespace {

using namespace sedonset;

// A small bed of each dimension whose files the fuzzer mutates (fuzz/corpus holds one
// of each, written by `sedonset run` with these settings).
const RunPlan& plan_of(int dim) {
  static const RunPlan p2 =
      *plan_from_text("[system]\ndim = 2\nn = 8\n[fluid]\ntheta = 0.1\nre_star = 10.0\n", "p2", {}).plan;
  static const RunPlan p3 =
      *plan_from_text("[system]\ndim = 3\nn = 8\n[fluid]\ntheta = 0.1\nre_star = 10.0\n", "p3", {}).plan;
  return dim == 2 ? p2 : p3;
}

void fuzz_config(const std::string& text) {
  const PlanResult r = plan_from_text(text, "fuzz.toml", {});
  if (r.plan) (void)resolved_toml(*r.plan);  // a plan that builds must also print
}

void fuzz_bed(const std::string& text, int dim) {
  try {
    if (dim == 2)
      (void)parse_bed_xyz<2>(text, "fuzz.xyz", plan_of(2));
    else
      (void)parse_bed_xyz<3>(text, "fuzz.xyz", plan_of(3));
  } catch (const std::runtime_error&) {
    // the clear error a bad file must give
  }
}

template <int D>
void fuzz_state(const std::string& bytes) {
  try {
    Engine<D> e = build_engine<D>(plan_of(D), 1);
    const bool file = bytes.rfind("SEDONSET CHECKPOINT\n", 0) == 0;
    StateReader r = file ? parse_checkpoint(bytes, "fuzz.ckpt") : StateReader(bytes, "fuzz.state");
    e.load(r);
    r.finish();
  } catch (const StateError&) {
    // the clear error a bad checkpoint must give
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  switch (data[0] % 8) {
    case 1:
      fuzz_bed(text, 2);
      break;
    case 3:
      fuzz_bed(text, 3);
      break;
    case 5:
      fuzz_state<2>(text);
      break;
    case 7:
      fuzz_state<3>(text);
      break;
    default:
      fuzz_config(text);
  }
  return 0;
}
