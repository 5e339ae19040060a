// The command line end to end: exit codes, messages, files kept after a blow-up, and
// final.xyz read back by ASE.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "command.hpp"
#include "helpers.hpp"
#include "io/files.hpp"

using namespace sedonset;

namespace {
using testkit::cli;
using Result = testkit::CliResult;
std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return dir / name;
}
const char* kSmall = "[system]\nn = 60\n[fluid]\ntheta = 0.05\nre_star = 10.0\n[run]\nt_max = 5.0\n";
}  // namespace

TEST(Cli, BadConfigListsEveryErrorAndExits2) {
  const auto dir = testkit::temp_dir("cli_bad");
  const auto cfg =
      write(dir, "bad.toml", "[fluid]\ntheta = 0\nre_star = 1.0\ndrag = \"stokes\"\n[contact]\nrestitution = 2.0\n");
  const Result r = cli({"run", cfg.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("3 errors in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("fluid.theta = 0: must be in (0, 100]"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("contact.restitution = 2.0: must be in (0, 1]"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));  // nothing started
}

// The command table is the command line: every entry is reachable by its name, has its
// own --help, and `sedonset --help` lists each once.
TEST(Cli, EveryCommandOfTheTableIsListedAndHasItsHelp) {
  const std::vector<Command> table = all_commands();
  ASSERT_EQ(table.size(), 17u);  // 6 run/config, 6 studies, 5 analyses
  const Result top = cli({"--help"});
  EXPECT_EQ(top.code, 0);
  std::set<std::string> names;
  for (const Command& c : table) {
    EXPECT_TRUE(names.insert(c.name).second) << c.name << " twice";
    EXPECT_FALSE(c.help.empty()) << c.name;
    EXPECT_NE(top.out.find("  " + c.name + " "), std::string::npos) << c.name << " not in --help:\n" << top.out;
    const Result h = cli({c.name, "--help"});
    EXPECT_EQ(h.code, 0) << c.name;
    EXPECT_NE(h.out.find(c.help.substr(0, 30)), std::string::npos) << c.name << ":\n" << h.out;
  }
}

TEST(Cli, MissingConfigAndBadOptions) {
  EXPECT_EQ(cli({"run", "/no/such.toml"}).code, 2);
  EXPECT_NE(cli({"run", "/no/such.toml"}).err.find("not a preset"), std::string::npos);
  EXPECT_EQ(cli({"run"}).code, 2);
  // An empty file (or /dev/null) is called empty, a folder a folder.
  const auto dir = testkit::temp_dir("cli_empty");
  const auto empty = write(dir, "empty.toml", "\n  \n");
  for (const std::string& f : {empty.string(), std::string("/dev/null")}) {
    const Result r = cli({"run", f});
    EXPECT_EQ(r.code, 2) << f;
    EXPECT_NE(r.err.find(f + ": the config file is empty"), std::string::npos) << r.err;
  }
  const Result d = cli({"run", dir.string()});
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("is a folder, not a config file"), std::string::npos) << d.err;
  EXPECT_EQ(cli({"frobnicate"}).code, 2);
  const Result p = cli({"params", "--theta", "-1", "--re-star", "1"});
  EXPECT_EQ(p.code, 2);
  EXPECT_NE(p.err.find("--theta"), std::string::npos) << p.err;
}

TEST(Cli, BlowUpStopsClearlyAndKeepsWhatWasWritten) {
  const auto dir = testkit::temp_dir("cli_blowup");
  // K = 20 m g': the weight of a few layers squeezes the bottom grains far past 20 %.
  const auto cfg = write(dir, "soft.toml", std::string(kSmall) + "[contact]\nstiffness = 20.0\n");
  const Result r = cli({"run", cfg.string(), "--out", (dir / "out").string(), "--set", "run.t_max=200", "--set",
                        "output.interval=0.05"});
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("numerical blow-up"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("raise contact.stiffness"), std::string::npos);
  // Where, how fast, and the K that would hold such an impact to an overlap of 0.1.
  EXPECT_NE(r.err.find("meeting at about"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at K = 20 such an impact needs K ≥"), std::string::npos) << r.err;
  const std::string ts = read_file(dir / "out" / "timeseries.csv");
  EXPECT_GT(std::count(ts.begin(), ts.end(), '\n'), 2);
  const std::string summary = read_file(dir / "out" / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"failed\""), std::string::npos);
  for (const auto& f : std::filesystem::directory_iterator(dir / "out"))
    EXPECT_NE(f.path().extension(), ".part") << f.path();
}

TEST(Cli, RunWritesEveryFileAndRefusesToOverwrite) {
  const auto dir = testkit::temp_dir("cli_run");
  const auto cfg = write(dir, "small.toml", kSmall);
  const auto out = dir / "out";
  const Result r = cli({"run", cfg.string(), "--out", out.string(), "--seed", "7", "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"config.toml", "summary.json", "timeseries.csv", "profiles.csv", "final.xyz"})
    EXPECT_TRUE(std::filesystem::exists(out / f)) << f;
  EXPECT_NE(read_file(out / "config.toml").find("seed = 7"), std::string::npos);
  EXPECT_EQ(read_file(out / "timeseries.csv").rfind("t,q_star,mobile,kinetic_energy,a_max,v_max", 0), 0u);
  EXPECT_EQ(read_file(out / "profiles.csv").rfind("z,phi,vx_grain,vx_fluid,ax_over_theta_g", 0), 0u);
  const std::string before = read_file(out / "summary.json");
  const Result again = cli({"run", cfg.string(), "--out", out.string(), "--quiet"});
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--force"), std::string::npos);
  EXPECT_EQ(read_file(out / "summary.json"), before);
  // The resolved config reproduces the run.
  const auto out2 = dir / "out2";
  ASSERT_EQ(cli({"run", (out / "config.toml").string(), "--out", out2.string(), "--quiet"}).code, 0);
  EXPECT_EQ(read_file(out / "timeseries.csv"), read_file(out2 / "timeseries.csv"));
  // phi-layers reads the folder back: one row per layer, the columns of the header.
  const Result pl = cli({"phi-layers", out.string(), "--dz", "1"});
  ASSERT_EQ(pl.code, 0) << pl.err;
  const auto rows = read_csv_table(out / "phi_layers.csv");
  ASSERT_FALSE(rows.empty());
  int grains = 0;
  for (const auto& row : rows) grains += std::stoi(row.at("grains"));
  EXPECT_EQ(grains, std::stoi(read_file(out / "final.xyz")));  // the xyz starts with N
  const Result bad = cli({"phi-layers", dir.string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("not a run folder"), std::string::npos);
}

TEST(Cli, SetMayComeBeforeTheConfig) {
  const auto dir = testkit::temp_dir("cli_set");
  const auto cfg = write(dir, "small.toml", kSmall);
  ASSERT_EQ(cli({"run", "--set", "run.t_max=1", "--set", "fluid.theta=0.07", cfg.string(), "--out",
                 (dir / "o").string(), "--quiet"})
                .code,
            0);
  const std::string c = read_file(dir / "o" / "config.toml");
  EXPECT_NE(c.find("theta = 0.07"), std::string::npos);
  EXPECT_NE(c.find("t_max = 1.0"), std::string::npos);
}

TEST(Cli, ConfigPrintsTheResolvedConfigWithoutRunning) {
  const Result r = cli({"config", "S-2-quick", "--set", "system.n=80"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("n = 80"), std::string::npos);
  EXPECT_NE(r.out.find("[derived]"), std::string::npos);
  EXPECT_NE(r.out.find("drag = \"linear\""), std::string::npos);
  const Result bad = cli({"config", "S-2-quick", "--set", "contact.restitution=0"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("contact.restitution = 0: must be in (0, 1]"), std::string::npos) << bad.err;
}

TEST(Cli, BenchTimesASettledBed) {
  const Result r = cli({"bench", "S-1-quick", "--set", "system.n=60", "--set", "fluid.phi_skip=0", "--settle", "1",
                        "--seconds", "0.05", "--repeats", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"median_particle_steps_per_second\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"n\":60"), std::string::npos) << r.out;
  // A bed of 60 grains one t0 after its lattice start still falls: its lists are rebuilt
  // within every few hundred steps (each rebuild when a grain has moved skin/2 = 0.15 D).
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GE(j.at("steps_per_list_build").get<double>(), 1.0);
  EXPECT_LT(j.at("steps_per_list_build").get<double>(), 1000.0) << r.out;
  // With fluid.phi_skip = 0 every scheduled refresh recomputes every grain.
  EXPECT_EQ(j.at("phi_work_fraction").get<double>(), 1.0) << r.out;
  // A bed at rest with the skip: hardly any of it (the settled bed of tests/physics
  // test_phi_skip.cpp keeps 9999 refreshes in 10 000).
  const Result rest =
      cli({"bench", "S-1-quick", "--set", "system.n=60", "--set", "fluid.theta=0.02", "--set", "fluid.phi_skip=0.01",
           "--set", "fluid.phi_skip_scope=grain", "--settle", "100", "--seconds", "0.05", "--repeats", "1"});
  ASSERT_EQ(rest.code, 0) << rest.err;
  EXPECT_LT(nlohmann::json::parse(rest.out).at("phi_work_fraction").get<double>(), 0.01) << rest.out;
}

TEST(Cli, BenchAbTimesThePartnerSumsAddedOnAgainstTheSlots) {
  // Both forms on one pinned contact pass, alternated in one process.
  const Result r = cli({"bench", "S-1-quick", "--set", "system.n=60", "--settle", "1", "--seconds", "0.05", "--repeats",
                        "1", "--ab", "sums", "--scalar-contacts"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("ab").get<std::string>(), "sums");
  EXPECT_GT(j.at("median_speedup").get<double>(), 0.0);
  // The plain bench says which form ran: added on by a one-thread pass, unless
  // --slot-sums, and always the slots for asperity clusters.
  const auto form = [](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"bench", "--settle", "0", "--seconds", "0.02", "--repeats", "1"};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result b = cli(args);
    EXPECT_EQ(b.code, 0) << b.err;
    return b.code == 0 ? nlohmann::json::parse(b.out).at("partner_sums").get<std::string>() : std::string();
  };
  EXPECT_EQ(form({"S-1-quick", "--set", "system.n=60"}), "added on");
  EXPECT_EQ(form({"S-1-quick", "--set", "system.n=60", "--slot-sums"}), "slots");
  EXPECT_EQ(form({"S-6-quick", "--set", "system.n=60"}), "slots");
  // Where both engines would run the same form the A/B is refused, with the reason.
  const Result two = cli({"bench", "S-1-quick", "--set", "system.n=60", "--ab", "sums", "--threads", "2"});
  EXPECT_EQ(two.code, 2);
  EXPECT_NE(two.err.find("--ab sums: the partner sums are added straight on only"), std::string::npos) << two.err;
  EXPECT_NE(two.err.find("--threads 2"), std::string::npos) << two.err;
  const Result asp = cli({"bench", "S-6-quick", "--set", "system.n=60", "--ab", "sums"});
  EXPECT_EQ(asp.code, 2);
  EXPECT_NE(asp.err.find("contact.friction = \"asperity\""), std::string::npos) << asp.err;
  const Result pinned = cli({"bench", "S-5", "--ab", "contacts", "--vector-contacts"});
  EXPECT_EQ(pinned.code, 2);
  EXPECT_NE(pinned.err.find("--vector-contacts excludes it"), std::string::npos) << pinned.err;
}

TEST(Cli, BenchAbTimesTheVectorAgainstTheScalarKernel) {
  // Cundall–Strack: the vector contact pass against the scalar one, in one process.
  const Result r = cli({"bench", "S-5", "--set", "system.n=60", "--settle", "1", "--seconds", "0.05", "--repeats", "2",
                        "--ab", "contacts"});
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("ab").get<std::string>(), "contacts");
  EXPECT_GE(j.at("stretches").get<int>(), 1);
  // A ratio of two timings of the same 100 steps: positive and finite.
  const double s = j.at("median_speedup").get<double>();
  EXPECT_GT(s, 0.0);
  EXPECT_LT(s, 1e3);
  const auto q = j.at("speedup_quartiles").get<std::vector<double>>();
  ASSERT_EQ(q.size(), 2u);
  EXPECT_LE(q[0], s);
  EXPECT_GE(q[1], s);
  // The plain bench says which contact pass ran: for Cundall–Strack, how often the timed
  // choice took each form of the vector pass.
  const Result cs =
      cli({"bench", "S-5", "--set", "system.n=60", "--settle", "0", "--seconds", "0.02", "--repeats", "1"});
  ASSERT_EQ(cs.code, 0) << cs.err;
  const std::string cs_kernel = nlohmann::json::parse(cs.out).at("contact_kernel").get<std::string>();
  EXPECT_EQ(cs_kernel.rfind("auto: vector", 0), 0u) << cs.out;
  EXPECT_NE(cs_kernel.find("branch-free in"), std::string::npos) << cs.out;
  EXPECT_NE(cs_kernel.find("with the branch in"), std::string::npos) << cs.out;
  const Result sc = cli({"bench", "S-5", "--set", "system.n=60", "--settle", "0", "--seconds", "0.02", "--repeats", "1",
                         "--scalar-contacts"});
  ASSERT_EQ(sc.code, 0) << sc.err;
  EXPECT_EQ(nlohmann::json::parse(sc.out).at("contact_kernel").get<std::string>(), "scalar") << sc.out;
  // Frictionless grains: the plain bench says how often the timed choice took each pass,
  // and --vector-contacts pins it.
  const Result fl =
      cli({"bench", "S-1-quick", "--set", "system.n=60", "--settle", "0", "--seconds", "0.02", "--repeats", "1"});
  ASSERT_EQ(fl.code, 0) << fl.err;
  EXPECT_EQ(nlohmann::json::parse(fl.out).at("contact_kernel").get<std::string>().rfind("auto: vector", 0), 0u)
      << fl.out;
  const Result fv = cli({"bench", "S-1-quick", "--set", "system.n=60", "--settle", "0", "--seconds", "0.02",
                         "--repeats", "1", "--vector-contacts"});
  ASSERT_EQ(fv.code, 0) << fv.err;
  EXPECT_EQ(nlohmann::json::parse(fv.out).at("contact_kernel").get<std::string>().rfind("vector (", 0), 0u) << fv.out;
  // Where both engines would run the same code the A/B is refused, with the reason.
  const Result none = cli({"bench", "S-6-quick", "--set", "system.n=60", "--ab", "contacts"});
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("--ab contacts: the vector contact pass serves round grains only"), std::string::npos)
      << none.err;
  const Result still = cli({"bench", "S-1", "--set", "system.n=60", "--set", "fluid.flow=still", "--ab", "phi"});
  EXPECT_EQ(still.code, 2);
  EXPECT_NE(still.err.find("--ab phi"), std::string::npos) << still.err;
  // The probe pass the same way, on a bed with the fluid on.
  const Result phi = cli({"bench", "S-1-quick", "--set", "system.n=60", "--settle", "1", "--seconds", "0.05",
                          "--repeats", "1", "--ab", "phi"});
  ASSERT_EQ(phi.code, 0) << phi.err;
  EXPECT_EQ(nlohmann::json::parse(phi.out).at("ab").get<std::string>(), "phi");
  EXPECT_GT(nlohmann::json::parse(phi.out).at("median_speedup").get<double>(), 0.0);
  // --ab picks the scalar engine itself: a --scalar-* flag with it is refused.
  const Result both = cli({"bench", "S-5", "--ab", "contacts", "--scalar-contacts"});
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
  const Result bad = cli({"bench", "S-5", "--ab", "lists"});
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.err.find("lists"), std::string::npos) << bad.err;
}

TEST(Cli, ParamsJson) {
  const Result r = cli({"params", "--dim", "3", "--theta", "0.1", "--re-star", "1", "--drag", "linear", "--json"});
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* k : {"\"B1\"", "\"B2\"", "\"v0\"", "\"re_p0\"", "\"tau_nu\"", "\"tau_theta\""})
    EXPECT_NE(r.out.find(k), std::string::npos) << k;
  EXPECT_NE(r.out.find("0.2738612"), std::string::npos) << r.out;  // v0 = 1.5 Θ/B1
}

TEST(Cli, Presets) {
  const Result l = cli({"preset", "--list"});
  ASSERT_EQ(l.code, 0);
  for (const char* p : {"S-1", "S-2", "S-3", "S-4", "S-1-quick", "S-2-quick", "S-3-quick", "S-4-quick"})
    EXPECT_NE(l.out.find(std::string(p) + "\n"), std::string::npos) << p;
  EXPECT_NE(cli({"preset", "S-4"}).out.find("lift = 1.0"), std::string::npos);
  EXPECT_EQ(cli({"preset", "S-99"}).code, 2);
}

TEST(Cli, FinalXyzReadsInAse) {
  const std::string python = SEDONSET_PYTHON;
  ASSERT_FALSE(python.empty()) << "no python3 with ase: run scripts/install-deps.sh";
  const auto dir = testkit::temp_dir("cli_xyz");
  const auto cfg = write(dir, "small.toml", kSmall);
  ASSERT_EQ(cli({"run", cfg.string(), "--out", (dir / "out").string(), "--quiet"}).code, 0);
  const auto script = write(dir, "check.py", R"(
import sys, ase.io
a = ase.io.read(sys.argv[1])
assert len(a) == 60, len(a)
assert list(a.pbc) == [True, True, False], a.pbc
v = a.get_velocities() if a.has("momenta") else a.arrays["velo"]
assert v.shape == (60, 3)
assert set(a.arrays["size_class"]) == {"small", "large"}
d = a.arrays["diameter"]
assert abs(d.mean() - 1.0) < 1e-9, d.mean()
print("ok")
)");
  const std::string cmd = python + " " + script.string() + " " + (dir / "out" / "final.xyz").string() + " > " +
                          (dir / "py.out").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "py.out");
}

TEST(Cli, TrajectoryFramesReadInAseAndEndAtTheFinalState) {
  // output.trajectory_interval: frames of extended XYZ every 1 t0 (a whole number of
  // steps, 0.9996 t0 here) of a 5 t0 run, at t = 0 and at the end, read back by ASE; the
  // last frame is the run's final state (final.xyz) and every frame carries spin, φ and
  // the fluid speed.
  const std::string python = SEDONSET_PYTHON;
  ASSERT_FALSE(python.empty()) << "no python3 with ase: run scripts/install-deps.sh";
  const auto dir = testkit::temp_dir("cli_trajectory");
  const auto cfg = write(dir, "small.toml", kSmall);
  ASSERT_EQ(
      cli({"run", cfg.string(), "--out", (dir / "out").string(), "--quiet", "--set", "output.trajectory_interval=1.0"})
          .code,
      0);
  const auto script = write(dir, "check.py", R"(
import sys, ase.io, numpy as np
frames = ase.io.read(sys.argv[1], index=":")
final = ase.io.read(sys.argv[2])
times = np.array([f.info["Time"] for f in frames])
assert len(frames) == 7, times                    # t = 0, 1, ..., 5 (in steps), and the end
assert times[0] == 0 and times[-1] == final.info["Time"], times
assert np.allclose(np.diff(times[:-1]), 1.0, atol=1e-3), times
last = frames[-1]
assert np.array_equal(last.positions, final.positions)
assert np.array_equal(last.arrays["velo"], final.arrays["velo"])
for f in frames:
    assert len(f) == 60
    phi = f.arrays["phi"]
    assert phi.min() > 0 and phi.max() <= 1, (phi.min(), phi.max())
    assert f.arrays["omega"].shape == (60, 3)
    assert np.all(f.arrays["u_fluid"] >= 0)
assert frames[-1].arrays["u_fluid"].max() > 0     # the fluid runs above the bed
print("ok")
)");
  const std::string cmd = python + " " + script.string() + " " + (dir / "out" / "trajectory.xyz").string() + " " +
                          (dir / "out" / "final.xyz").string() + " > " + (dir / "py.out").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "py.out");
  // `plot movie`: the side view over time, as MP4 (ffmpeg) or GIF, and a strip of frames.
  const Result movie = cli({"plot", "movie", (dir / "out").string()});
  ASSERT_EQ(movie.code, 0) << movie.err;
  const bool mp4 = std::filesystem::exists(dir / "out" / "movie.mp4");
  EXPECT_GT(std::filesystem::file_size(dir / "out" / (mp4 ? "movie.mp4" : "movie.gif")), 10000u);
  EXPECT_GT(std::filesystem::file_size(dir / "out" / "movie-strip.png"), 10000u);
  // An onset run writes the frames of its ramp, from the prepared bed to its final state.
  const auto onset = write(dir, "onset.toml",
                           testkit::tiny_bed("",
                                             "[run]\nprotocol = \"onset\"\nt_max = 40.0\n"
                                             "[onset]\ndwell = 2.0\nhold_max = 15.0\n"));
  ASSERT_EQ(cli({"run", onset.string(), "--out", (dir / "onset").string(), "--quiet", "--set",
                 "output.trajectory_interval=2.0"})
                .code,
            0);
  const std::string traj = read_file(dir / "onset" / "trajectory.xyz"), fin = read_file(dir / "onset" / "final.xyz");
  EXPECT_GT(std::count(traj.begin(), traj.end(), '\n'), 5 * 26);  // at least five frames of 24 grains
  EXPECT_EQ(traj.substr(traj.size() - fin.size()), fin);          // the last frame is final.xyz
  // A trajectory interval below dt is refused like any config error.
  const Result bad =
      cli({"run", cfg.string(), "--out", (dir / "bad").string(), "--set", "output.trajectory_interval=1e-9"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("output.trajectory_interval = 1e-09: must be 0 (off) or at least one time step"),
            std::string::npos)
      << bad.err;
}

TEST(Cli, MuEffForwardInverseAndErrors) {
  const Result f = cli({"mu-eff", "--n", "2", "--a-over-d", "0.2", "--json"});
  ASSERT_EQ(f.code, 0) << f.err;
  const auto j = nlohmann::json::parse(f.out);
  EXPECT_EQ(j.at("n").get<int>(), 2);
  EXPECT_NEAR(j.at("mu_eff").get<double>(), std::tan(2 * std::asin(0.2)), 1e-12);  // n = 2 closed form
  const Result inv = cli({"mu-eff", "--n", "2", "--mu-eff", std::to_string(j.at("mu_eff").get<double>()), "--json"});
  ASSERT_EQ(inv.code, 0) << inv.err;
  EXPECT_NEAR(nlohmann::json::parse(inv.out).at("a_over_d").get<double>(), 0.2, 1e-6);  // to_string: 6 decimals
  const Result bad = cli({"mu-eff", "--n", "2", "--a-over-d", "0.9"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--a-over-d 0.9: for n = 2 the groove holds only for a/d in (0, 0.707107)"), std::string::npos)
      << bad.err;
  EXPECT_EQ(cli({"mu-eff", "--n", "3"}).code, 2);
  EXPECT_EQ(cli({"mu-eff", "--n", "7", "--a-over-d", "0.2"}).code, 2);
}

TEST(Cli, AsperityRunWritesItsShapeAndDrawsTheBed) {
  const auto dir = testkit::temp_dir("cli_asperity");
  const Result r = cli({"run", "S-6-quick", "--set", "system.n=40", "--set", "run.t_max=5", "--set", "grain.mu_eff=0.6",
                        "--out", (dir / "a").string(), "--quiet"});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string xyz = read_file(dir / "a" / "final.xyz");
  EXPECT_NE(xyz.find(":orientation:R:1"), std::string::npos);
  EXPECT_NE(xyz.find(" asperities=3 asperity_diameter="), std::string::npos);
  // μ_eff = 0.6 was solved for a/d and written back.
  const std::string cfg = read_file(dir / "a" / "config.toml");
  EXPECT_NE(cfg.find("a_over_d = 0.35275"), std::string::npos) << cfg;
  // Clear errors: 3D clusters, a/d past the groove limit.
  Result bad = cli({"config", "S-1-quick", "--set", "contact.friction=\"asperity\""});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("asperity clusters are 2D only"), std::string::npos) << bad.err;
  bad = cli({"config", "S-6-quick", "--set", "grain.a_over_d=1.5"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("grain.a_over_d = 1.5: must be in (0, 1) for grain.asperities = 3"), std::string::npos)
      << bad.err;
#ifdef SEDONSET_PYTHON
  if (std::string(SEDONSET_PYTHON).empty()) GTEST_SKIP() << "no python3 with matplotlib";
  ASSERT_EQ(cli({"plot", "bed", (dir / "a" / "final.xyz").string()}).code, 0);
  EXPECT_GT(std::filesystem::file_size(dir / "a" / "bed.png"), 1000u);
#endif
}
