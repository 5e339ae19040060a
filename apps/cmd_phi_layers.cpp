// `sedonset phi-layers RUN_DIR`: the packing fractions a run's final bed presents to its
// grains, layer by layer (analysis/phi_layers.hpp), into RUN_DIR/phi_layers.csv.
#include <fmt/format.h>

#include <fstream>
#include <memory>
#include <ostream>
#include <sstream>
#include <utility>

#include "analysis/phi_layers.hpp"
#include "command.hpp"
#include "io/bed_file.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"

namespace sedonset {

namespace {
template <int D>
std::vector<PhiLayerRow> layers_of(const RunPlan& plan, const std::filesystem::path& xyz, double dz) {
  Box<D> box;
  box.length[0] = plan.lx;
  if constexpr (D == 3) box.length[1] = plan.ly;
  return phi_layers<D>(read_bed_xyz<D>(xyz, plan), box, plan.engine.d_large, plan.engine.fluid.layer_dz, dz);
}

int cmd_phi_layers(const std::string& run_dir, double dz, std::ostream& out, std::ostream& err) {
  const std::filesystem::path dir(run_dir), cfg = dir / "config.toml";
  const std::filesystem::path xyz = std::filesystem::exists(dir / "final.xyz") ? dir / "final.xyz" : dir / "bed.xyz";
  if (!std::filesystem::exists(cfg) || !std::filesystem::exists(xyz)) {
    err << fmt::format("sedonset: {}: not a run folder (needs config.toml and final.xyz or bed.xyz)\n", run_dir);
    return 2;
  }
  std::ifstream in(cfg);
  std::stringstream text;
  text << in.rdbuf();
  const PlanResult pr = plan_from_text(text.str(), cfg.string(), {});
  if (!pr.plan) {
    for (const std::string& e : pr.errors) err << "sedonset: " << cfg.string() << ": " << e << "\n";
    return 2;
  }
  if (pr.plan->engine.friction == Friction::kAsperity) {
    err << "sedonset: phi-layers: asperity clusters are not round grains; the probe φ is defined on their effective "
           "disks only in a run\n";
    return 2;
  }
  std::vector<PhiLayerRow> rows;
  try {
    rows = pr.plan->dim == 2 ? layers_of<2>(*pr.plan, xyz, dz) : layers_of<3>(*pr.plan, xyz, dz);
  } catch (const std::exception& e) {
    err << "sedonset: " << e.what() << "\n";
    return 2;
  }
  write_file_atomic(dir / "phi_layers.csv", phi_layers_csv(rows));
  out << fmt::format("{:>7} {:>6} {:>9} {:>9} {:>9} {:>9}\n", "z", "grains", "φ slab", "φ local", "φ others",
                     "φ layer");
  for (const PhiLayerRow& r : rows) {
    if (r.grains == 0) continue;
    out << fmt::format("{:>7.3g} {:>6} {:>9.4f} {:>9.4f} {:>9.4f} {:>9.4f}\n", r.z, r.grains, r.slab, r.local, r.others,
                       r.layer);
  }
  out << fmt::format("written: {}\n", (dir / "phi_layers.csv").string());
  return 0;
}

}  // namespace

Command phi_layers_command() {
  auto phi = std::make_shared<std::pair<std::string, double>>("", 0.5);  // run folder, --dz
  return {"phi-layers", "φ seen by a run's grains per layer: slab, local probe, without self, layer average (CSV)",
          [phi](CLI::App& c) {
            c.add_option("run_dir", phi->first, "a run folder (config.toml and final.xyz)")->required();
            c.add_option("--dz", phi->second, "layer height, D (default 0.5)")->check(CLI::Range(0.01, 10.0));
          },
          [phi](std::ostream& out, std::ostream& err) { return cmd_phi_layers(phi->first, phi->second, out, err); }};
}

}  // namespace sedonset
