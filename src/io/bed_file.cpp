#include "io/bed_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/state_hash.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"

namespace sedonset {

namespace {

/// value of key=... (or key="...") in the comment line; empty if absent.
std::string header_value(const std::string& line, const std::string& key) {
  const std::string pat = key + "=";
  std::size_t at = 0;
  while ((at = line.find(pat, at)) != std::string::npos) {
    if (at == 0 || line[at - 1] == ' ') break;
    at += pat.size();
  }
  if (at == std::string::npos) return "";
  at += pat.size();
  if (at < line.size() && line[at] == '"') {
    const std::size_t end = line.find('"', at + 1);
    return line.substr(at + 1, end == std::string::npos ? std::string::npos : end - at - 1);
  }
  const std::size_t end = line.find(' ', at);
  return line.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

bool close(double a, double b, double rel = 1e-8) { return std::abs(a - b) <= rel * std::max(1.0, std::abs(b)); }

}  // namespace

template <int D>
Grains<D> read_bed_xyz(const std::filesystem::path& file, const RunPlan& plan) {
  if (!std::filesystem::is_regular_file(file))
    throw std::runtime_error(fmt::format("onset.bed = {}: no such file", file.string()));
  return parse_bed_xyz<D>(read_file(file), file.string(), plan);
}

template <int D>
Grains<D> parse_bed_xyz(const std::string& text, const std::string& name, const RunPlan& plan) {
  auto fail = [&](const std::string& what) {
    return std::runtime_error(fmt::format("onset.bed = {}: {}", name, what));
  };
  std::istringstream in(text);
  std::string line;
  std::size_t n = 0;
  if (!std::getline(in, line) || !(std::istringstream(line) >> n)) throw fail("line 1 is not a grain count");
  std::string header;
  std::getline(in, header);
  if (n != plan.n) throw fail(fmt::format("{} grains, but system.n = {}", n, plan.n));
  if (header_value(header, "dim") != std::to_string(D))
    throw fail(fmt::format("dim = {}, but system.dim = {}", header_value(header, "dim"), D));
  std::istringstream lat(header_value(header, "Lattice"));
  double L[9] = {};
  for (double& v : L) lat >> v;
  if (!close(L[0], plan.lx) || (D == 3 && !close(L[4], plan.ly)))
    throw fail(fmt::format("box {:g} × {:g}, but the config gives system.lx = {:g}{}", L[0], L[4], plan.lx,
                           D == 3 ? fmt::format(", system.ly = {:g}", plan.ly) : ""));
  const bool clusters = plan.engine.friction == Friction::kAsperity;
  const bool has_orientation = header.find(":orientation:") != std::string::npos;
  if (clusters) {
    const AsperityModel& am = plan.engine.asperity;
    double ring = -1.0;
    std::istringstream(header_value(header, "asperity_ring")) >> ring;
    if (!has_orientation || header_value(header, "asperities") != std::to_string(am.n) || !close(ring, am.a, 1e-6))
      throw fail(fmt::format("not a bed of {}-asperity clusters with ring a = {:.6g} (the config's grain.* keys)", am.n,
                             am.a));
  }

  // Files since the checksum key (io/run_output.cpp) are checked whole before any row is
  // read; older files have none.
  const std::string checksum = header_value(header, "checksum");
  if (!checksum.empty()) {
    std::size_t begin = static_cast<std::size_t>(in.tellg()), end = begin;
    for (std::size_t k = 0; k < n && end != std::string::npos; ++k) {
      end = text.find('\n', end);
      if (end != std::string::npos) ++end;
    }
    if (end == std::string::npos) throw fail(fmt::format("truncated: fewer than the {} grain rows the count says", n));
    if (checksum != "fnv1a-" + hex64(fnv1a(std::string_view(text).substr(begin, end - begin))))
      throw fail("damaged: its checksum does not match its grain rows");
  }

  std::vector<bool> seen(n, false);
  struct Row {
    Vec<D> x, v;
    double d, orientation;
    Species s;
  };
  std::vector<Row> rows(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::getline(in, line)) throw fail(fmt::format("{} grain rows, the count says {}", k, n));
    std::istringstream r(line);
    std::string species, size_class;
    double x[3], v[3], d, radius;
    long id = -1;
    r >> species >> x[0] >> x[1] >> x[2] >> v[0] >> v[1] >> v[2] >> d >> radius >> size_class >> id;
    double orientation = 0.0;
    if (has_orientation) r >> orientation;
    if (!r || id < 0 || static_cast<std::size_t>(id) >= n || seen[static_cast<std::size_t>(id)])
      throw fail(fmt::format("line {} is not a grain row with a new id below {}", k + 3, n));
    seen[static_cast<std::size_t>(id)] = true;
    const Species s = size_class == "small" ? Species::kSmall : Species::kLarge;
    const double want = s == Species::kSmall ? plan.sizes.small : plan.sizes.large;
    if (!close(d, want, 1e-6))
      throw fail(fmt::format("line {}: diameter {:g}, but a {} grain of this config has {:g} (system.size_ratio)",
                             k + 3, d, size_class, want));
    Row& row = rows[static_cast<std::size_t>(id)];
    row.x[0] = x[0], row.v[0] = v[0];
    row.x[kZ<D>] = x[2], row.v[kZ<D>] = v[2];
    if constexpr (D == 3) row.x[1] = x[1], row.v[1] = v[1];
    row.d = want;
    row.orientation = orientation;
    row.s = s;
  }
  Grains<D> g;
  for (const Row& row : rows) {
    g.add(row.x, row.d, row.s);
    g.v.back() = row.v;
    g.orientation.back() = row.orientation;
    if (clusters) g.inertia.back() = g.mass.back() * plan.asperity_inertia_per_mass * row.d * row.d;
  }
  g.vp = g.v;
  return g;
}

bool is_bed_state(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  char head[8] = {};
  in.read(head, sizeof head);
  return in.gcount() == sizeof head && std::string(head, sizeof head) == "SEDONSET";
}

namespace {
constexpr const char* kBedKind = "bed";
}

template <int D>
void write_bed_state(const std::filesystem::path& file, const Engine<D>& e) {
  StateWriter w;
  w.field("checkpoint.kind", std::string(kBedKind));
  e.save(w);
  write_checkpoint(file, w);
}

template <int D>
void read_bed_state(const std::filesystem::path& file, Engine<D>& e) {
  try {
    StateReader r = read_checkpoint(file);
    std::string kind;
    r.field("checkpoint.kind", kind);
    if (kind != kBedKind) r.invalid("not a bed state (a checkpoint of a " + kind + " run)");
    e.load(r);
    r.finish();
  } catch (const StateError& err) {
    throw std::runtime_error(std::string("onset.bed = ") + err.what());
  }
}

template void write_bed_state<2>(const std::filesystem::path&, const Engine<2>&);
template void write_bed_state<3>(const std::filesystem::path&, const Engine<3>&);
template void read_bed_state<2>(const std::filesystem::path&, Engine<2>&);
template void read_bed_state<3>(const std::filesystem::path&, Engine<3>&);

template Grains<2> read_bed_xyz<2>(const std::filesystem::path&, const RunPlan&);
template Grains<3> read_bed_xyz<3>(const std::filesystem::path&, const RunPlan&);
template Grains<2> parse_bed_xyz<2>(const std::string&, const std::string&, const RunPlan&);
template Grains<3> parse_bed_xyz<3>(const std::string&, const std::string&, const RunPlan&);

}  // namespace sedonset
