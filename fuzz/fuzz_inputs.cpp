// libFuzzer target over what sedonset reads from users and from disk (issue #16): the
// config parser and validator (parse → validate → plan), and the bed-file reader. The
// first byte chooses: even, the rest is a config (TOML); odd, a bed file (extended XYZ)
// read against a fixed 2D or 3D plan. Bad input must come back as error messages or a
// std::runtime_error naming the problem; anything else (another exception, a crash, a
// sanitizer report) is a finding. `make test` runs it on fuzz/corpus (README "Testing").
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "io/bed_file.hpp"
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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] % 2 == 0)
    fuzz_config(text);
  else
    fuzz_bed(text, data[0] % 4 == 1 ? 2 : 3);
  return 0;
}
