// An onset run (MODEL.md §6, S-M): prepare a static bed by cessation at Θ_prep (new seeds
// until one stops), or read one (onset.bed); then ramp Θ at fixed Re* (protocol/onset.hpp).
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>

#include "core/state_hash.hpp"
#include "io/bed_file.hpp"
#include "io/files.hpp"
#include "io/run_output.hpp"
#include "protocol/blowup.hpp"
#include "run/run.hpp"

namespace sedonset {

namespace {

/// The engine as the ramp's Bed: Θ changes the fluid coefficients at fixed Re* (MODEL.md §4:
/// "recomputed at each Θ level, holding Re* constant"), and with them v0 and v_thresh.
template <int D>
class EngineBed {
 public:
  EngineBed(Engine<D>& e, const RunPlan& plan, std::function<void(double theta, double t)> on_level,
            std::function<void()> on_frame = {})
      : e_(e), plan_(plan), on_level_(std::move(on_level)), on_frame_(std::move(on_frame)) {
    if (on_frame_ && plan.cessation.frame_interval > 0.0)
      frame_every_ = std::max(1L, std::lround(plan.cessation.frame_interval / plan.engine.dt));
  }

  void set_theta(double theta) {
    FluidInputs fi = plan_.fluid_inputs;
    fi.theta = theta;
    const FluidCoefficients c = derive_coefficients(fi);
    e_.set_fluid_coefficients(c.B1, c.B2, c.v0);
    v_thresh_ = plan_.onset.v_thresh * c.v0;
    if (on_level_) on_level_(theta, e_.time());
  }

  OnsetCheck advance(double duration) {
    const long steps = std::max(1L, std::lround(duration / plan_.engine.dt));
    OnsetCheck c;
    for (long k = 0; k < steps; ++k) {
      e_.step();
      if (frame_every_ && e_.steps() % frame_every_ == 0) on_frame_();
      if (e_.max_overlap() > plan_.cessation.max_overlap) {
        c.ok = false;
        c.message = blowup_message(e_, plan_.cessation.max_overlap, 0.1, "lower onset.theta_max");
        break;
      }
    }
    const Sample s = measure(e_, v_thresh_);
    c.t = e_.time();
    c.q_star = s.q_star;
    c.a_max = s.a_max;
    c.v_max = s.v_max;
    c.v_thresh = v_thresh_;
    c.mobile = s.mobile;
    if (c.ok && !(std::isfinite(s.kinetic_energy) && std::isfinite(s.a_max))) {
      c.ok = false;
      c.message = fmt::format("numerical blow-up at t = {:.6g}: non-finite velocity or force", e_.time());
    }
    return c;
  }

  double time() const { return e_.time(); }

 private:
  Engine<D>& e_;
  const RunPlan& plan_;
  std::function<void(double, double)> on_level_;
  std::function<void()> on_frame_;  ///< output.trajectory_interval: a frame of the ramp
  long frame_every_ = 0;
  double v_thresh_ = 0.0;
};

std::string ramp_csv(const OnsetResult& r) {
  std::string out = "t,theta,level,phase,q_star,a_max,v_max,mobile\n";
  for (const RampRow& h : r.history)
    out += fmt::format("{:.10g},{:.10g},{},{},{:.10g},{:.10g},{:.10g},{}\n", h.t, h.theta, h.level,
                       h.hold ? "hold" : "dwell", h.q_star, h.a_max, h.v_max, h.mobile);
  return out;
}

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

template <int D>
RunOutcome onset_dim(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  namespace fs = std::filesystem;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const fs::path dir = opt.out_dir;
  fs::create_directories(dir);
  write_file_atomic(dir / "config.toml", resolved_toml(plan, false));

  RunOutcome out;
  OnsetOutcome oo;
  std::optional<Engine<D>> engine;
  auto finish = [&](int code) {
    oo.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();
    out.onset = oo;
    out.exit_code = code;
    return out;
  };

  // 1. The static bed.
  if (!plan.bed_file.empty()) {
    Box<D> box;
    box.length[0] = plan.lx;
    if constexpr (D == 3) box.length[1] = plan.ly;
    EngineParams params = plan.engine;
    params.threads = opt.threads;
    if (is_bed_state(plan.bed_file)) {
      // The whole state of the prepared bed: the ramp is the one it would have had.
      engine.emplace(build_engine<D>(plan, opt.threads));
      read_bed_state(plan.bed_file, *engine);
    } else {
      engine.emplace(read_bed_xyz<D>(plan.bed_file, plan), box, params);
      if (plan.engine.friction == Friction::kCundallStrack)
        oo.note =
            "the bed was read from extended XYZ: its tangential springs start unloaded (onset.bed = DIR/bed.ckpt "
            "keeps them)";
    }
    oo.bed_from_file = true;
  } else {
    CessationHooks hooks;
    hooks.interrupt = opt.interrupt;
    for (int k = 0; k < plan.onset.prep_attempts; ++k) {
      RunPlan prep = plan;
      prep.seed = plan.seed + 1000003ULL * static_cast<std::uint64_t>(k);
      engine.emplace(build_engine<D>(prep, opt.threads));
      if (opt.progress)
        log << fmt::format("\r  preparing a bed at Θ = {:g} (seed {}) ...   ", plan.onset.theta_prep, prep.seed)
            << std::flush;
      out.result = run_cessation(*engine, plan.cessation, hooks);
      oo.prep_runs = k + 1;
      if (out.result.status == RunStatus::kInterrupted) {
        oo.ramp.status = OnsetStatus::kInterrupted;
        oo.ramp.message = out.result.message;
        return finish(130);
      }
      if (out.result.status == RunStatus::kStopped) {
        oo.prep_seed = prep.seed;
        oo.prep_t_stop = out.result.t_stop;
        break;
      }
    }
    if (oo.prep_t_stop < 0) {
      oo.ramp.status = OnsetStatus::kFailed;
      oo.ramp.message = fmt::format(
          "no static bed: {} preparation runs at onset.theta_prep = {:g} were still moving at t = {:g} (run.t_max, "
          "run.t_max_advective) "
          "(raise run.t_max or onset.prep_attempts, or lower onset.theta_prep)",
          oo.prep_runs, plan.onset.theta_prep, plan.cessation.t_max);
    }
  }
  if (oo.ramp.status != OnsetStatus::kFailed) {
    write_file_atomic(dir / "bed.xyz", xyz_frame(*engine));
    write_bed_state(dir / "bed.ckpt", *engine);
    // 2. The ramp.
    const long steps0 = engine->steps();
    std::function<void(double, double)> on_level;
    if (opt.progress)
      on_level = [&](double theta, double t) {
        log << fmt::format("\r  ramp: Θ = {:.4g} at t = {:.1f} (static so far; top {:g})   ", theta, t,
                           plan.onset.theta_max)
            << std::flush;
      };
    std::optional<StreamingFile> trajectory;  // the ramp's frames (output.trajectory_interval)
    std::function<void()> on_frame;
    long last_frame = -1;
    if (plan.cessation.frame_interval > 0.0) {
      trajectory.emplace(dir / "trajectory.xyz");
      on_frame = [&] {
        trajectory->stream() << xyz_frame(*engine);
        last_frame = engine->steps();
      };
      on_frame();
    }
    EngineBed<D> bed(*engine, plan, on_level, on_frame);
    oo.ramp = run_ramp(bed, plan.onset, opt.interrupt);
    if (trajectory) {
      if (last_frame != engine->steps()) on_frame();  // the last frame is the final state
      trajectory->commit();
    }
    oo.steps = engine->steps() - steps0;
    if (opt.progress) log << "\n";
    write_file_atomic(dir / "ramp.csv", ramp_csv(oo.ramp));
    write_file_atomic(dir / "final.xyz", xyz_frame(*engine));
    oo.state_hash = hex64(state_hash(engine->grains()));
  }
  const OnsetResult& r = oo.ramp;
  oo.wall_seconds = std::chrono::duration<double>(clock::now() - start).count();

  nlohmann::ordered_json j;
  j["protocol"] = "onset";
  j["status"] = to_string(r.status);
  j["theta_f"] = number_or_null(r.theta_f);
  j["t_m"] = number_or_null(r.t_m);
  j["q_steady"] = number_or_null(r.q_steady);
  j["t_hold_start"] = number_or_null(r.t_hold_start);
  j["t_stop"] = nullptr;  // the record fields every study reads
  j["t_end"] = r.t_end;
  j["q_star"] = std::isfinite(r.q_steady) ? r.q_steady : 0.0;
  j["levels_climbed"] = r.levels.size();
  j["theta_last"] = r.levels.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(r.levels.back().theta);
  j["bed_from_file"] = oo.bed_from_file;
  if (oo.bed_from_file) j["bed_file"] = plan.bed_file;
  if (!oo.note.empty()) j["note"] = oo.note;
  j["prep_runs"] = oo.prep_runs;
  j["prep_seed"] = oo.prep_seed;
  j["prep_t_stop"] = oo.prep_t_stop >= 0 ? nlohmann::ordered_json(oo.prep_t_stop) : nlohmann::ordered_json(nullptr);
  j["theta_prep"] = plan.onset.theta_prep;
  add_run_fields(j, plan, oo.steps);
  j["message"] = r.message;
  if (!oo.state_hash.empty()) j["state_hash"] = oo.state_hash;
  j["wall_seconds"] = oo.wall_seconds;
  nlohmann::ordered_json levels = nlohmann::ordered_json::array();
  for (const RampLevel& l : r.levels)
    levels.push_back({{"theta", l.theta},
                      {"t_start", l.t_start},
                      {"t_end", l.t_end},
                      {"moved", l.moved},
                      {"hold", l.hold},
                      {"failed", l.failed}});
  j["levels"] = std::move(levels);
  write_file_atomic(dir / "summary.json", j.dump(2) + "\n");

  switch (r.status) {
    case OnsetStatus::kFailed:
      return finish(3);
    case OnsetStatus::kInterrupted:
      return finish(130);
    default:
      return finish(0);
  }
}

}  // namespace

RunOutcome execute_onset(const RunPlan& plan, const RunOptions& opt, std::ostream& log) {
  return plan.dim == 2 ? onset_dim<2>(plan, opt, log) : onset_dim<3>(plan, opt, log);
}

}  // namespace sedonset
