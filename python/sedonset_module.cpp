// The `sedonset` Python module (pybind11; docs/USAGE.md "Python"): configs read, overridden and
// validated with the command line's own messages (sedonset.ConfigError), one run with its
// summary, time series and profiles as dicts of numpy arrays, an engine stepped from
// Python with its positions, velocities and φ as numpy arrays, and the threshold study.
// Everything goes through the same code as the command line: a run from Python writes
// the same folder, bit for bit, as `sedonset run`.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <memory>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "cli.hpp"
#include "command.hpp"
#include "io/config.hpp"
#include "io/files.hpp"
#include "io/run_plan.hpp"
#include "run/run.hpp"

namespace py = pybind11;
using namespace sedonset;

namespace {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// An override's value as the command line's --set takes it.
std::string override_text(const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(v)) return std::to_string(v.cast<long long>());
  if (py::isinstance<py::float_>(v)) return fmt::format("{}", v.cast<double>());  // shortest round trip
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string out = "[";
    for (const py::handle& x : v) {
      out += out.size() > 1 ? ", " : "";
      out += py::isinstance<py::str>(x) ? "\"" + x.cast<std::string>() + "\"" : override_text(x);
    }
    return out + "]";
  }
  throw py::type_error("an override value must be a bool, int, float, str or list");
}

py::object to_python(const Value& v) {
  return std::visit([](const auto& x) { return py::object(py::cast(x)); }, v);
}

/// A config: a TOML file or preset name, and overrides in the order they were set.
class ModConfig {
 public:
  ModConfig(const std::string& source, const py::dict& set) : source_(source) {
    std::ostringstream err;
    if (!read_config_source(source, text_, stem_, err)) throw ConfigError(trim(err.str()));
    for (const auto& [k, v] : set) overrides_.push_back(k.cast<std::string>() + "=" + override_text(v));
  }
  static ModConfig from_text(const std::string& text, const std::string& name, const py::dict& set) {
    ModConfig c;
    c.source_ = c.stem_ = name;
    c.text_ = text;
    for (const auto& [k, v] : set) c.overrides_.push_back(k.cast<std::string>() + "=" + override_text(v));
    return c;
  }

  ModConfig& set(const std::string& key, const py::object& value) {
    overrides_.push_back(key + "=" + override_text(value));
    return *this;
  }

  /// The plan, or ConfigError with every message the command line would print.
  RunPlan plan() const {
    PlanResult p = plan_from_text(text_, source_, overrides_);
    if (!p.plan) {
      std::ostringstream err;
      print_errors(source_, p.errors, err);
      throw ConfigError(trim(err.str()));
    }
    return *p.plan;
  }

  void validate() const { (void)plan(); }
  std::string resolved() const { return resolved_toml(plan(), false); }
  py::object get(const std::string& key) const {
    const RunPlan p = plan();
    auto it = p.config.values.find(key);
    if (it == p.config.values.end()) throw py::key_error(key + ": not a key of this config (sedonset keys lists them)");
    return to_python(it->second);
  }
  py::dict values() const {
    py::dict d;
    for (const auto& [k, v] : plan().config.values) d[py::str(k)] = to_python(v);
    return d;
  }

  const std::string& source() const { return source_; }
  const std::string& stem() const { return stem_; }
  const std::vector<std::string>& overrides() const { return overrides_; }

 private:
  ModConfig() = default;
  static std::string trim(std::string s) {
    while (!s.empty() && s.back() == '\n') s.pop_back();
    const std::string prefix = "sedonset: ";
    if (s.rfind(prefix, 0) == 0) s.erase(0, prefix.size());
    return s;
  }
  std::string source_, text_, stem_;
  std::vector<std::string> overrides_;
};

/// A CSV file of sedonset's as a dict of column → numpy array (text columns stay lists).
py::dict csv_columns(const std::filesystem::path& file) {
  const auto rows = read_csv_table(file);
  py::dict out;
  if (rows.empty()) return out;
  for (const auto& [name, first] : rows.front()) {
    std::vector<double> numbers;
    bool numeric = true;
    for (const auto& r : rows) {
      const std::string& t = r.at(name);
      char* end = nullptr;
      const double x = std::strtod(t.c_str(), &end);
      if (t.empty() || end != t.c_str() + t.size()) {
        numeric = false;
        break;
      }
      numbers.push_back(x);
    }
    if (numeric) {
      out[py::str(name)] = py::array_t<double>(static_cast<py::ssize_t>(numbers.size()), numbers.data());
    } else {
      py::list texts;
      for (const auto& r : rows) texts.append(r.at(name));
      out[py::str(name)] = texts;
    }
  }
  return out;
}

py::object json_file(const std::filesystem::path& file) {
  return py::module_::import("json").attr("loads")(read_file(file));
}

/// One run into `out` (default runs/NAME, as the command line): its summary and files.
py::dict run(const ModConfig& cfg, const std::string& out, int threads, bool resume) {
  const RunPlan plan = cfg.plan();
  RunOptions opt;
  opt.out_dir = out.empty() ? std::filesystem::path("runs") / cfg.stem() : std::filesystem::path(out);
  opt.threads = threads;
  opt.resume = resume ? RunOptions::Resume::kRequired : RunOptions::Resume::kNever;
  std::ostringstream log;
  RunOutcome o;
  {
    py::gil_scoped_release free;  // a long run lets other Python threads go on
    o = execute_run(plan, opt, log);
  }
  py::dict d;
  d["dir"] = opt.out_dir.string();
  d["exit_code"] = o.exit_code;
  d["summary"] = json_file(opt.out_dir / "summary.json");
  const auto dir = opt.out_dir;
  if (std::filesystem::exists(dir / "timeseries.csv")) d["timeseries"] = csv_columns(dir / "timeseries.csv");
  if (std::filesystem::exists(dir / "profiles.csv")) d["profiles"] = csv_columns(dir / "profiles.csv");
  if (std::filesystem::exists(dir / "ramp.csv")) d["ramp"] = csv_columns(dir / "ramp.csv");
  return d;
}

/// An engine stepped from Python: the bed of a config at its lattice start.
class ModEngine {
 public:
  ModEngine(const ModConfig& cfg, int threads) {
    const RunPlan plan = cfg.plan();
    if (plan.dim == 2)
      e_ = std::make_unique<Engine<2>>(build_engine<2>(plan, threads));
    else
      e_ = std::make_unique<Engine<3>>(build_engine<3>(plan, threads));
  }
  void step(long n) {
    py::gil_scoped_release free;
    std::visit(
        [n](auto& e) {
          for (long k = 0; k < n; ++k) e->step();
        },
        e_);
  }
  double time() const {
    return std::visit([](const auto& e) { return e->time(); }, e_);
  }
  long steps() const {
    return std::visit([](const auto& e) { return e->steps(); }, e_);
  }
  int dim() const { return e_.index() == 0 ? 2 : 3; }
  std::size_t size() const {
    return std::visit([](const auto& e) { return e->grains().size(); }, e_);
  }
  /// Positions in the box (periodic axes wrapped), rows by grain id.
  py::array_t<double> positions() const {
    return std::visit([](const auto& e) { return rows(*e, [&](std::size_t i) { return wrapped(*e, i); }); }, e_);
  }
  py::array_t<double> velocities() const {
    return std::visit([](const auto& e) { return rows(*e, [&](std::size_t i) { return e->grains().v[i]; }); }, e_);
  }
  py::array_t<double> phi() const {
    return std::visit([](const auto& e) { return column(*e, e->grains().phi); }, e_);
  }
  py::array_t<double> diameters() const {
    return std::visit([](const auto& e) { return column(*e, e->grains().diameter); }, e_);
  }
  double kinetic_energy() const {
    return std::visit([](const auto& e) { return e->kinetic_energy(); }, e_);
  }

 private:
  template <int D>
  static Vec<D> wrapped(const Engine<D>& e, std::size_t i) {
    Vec<D> x = e.grains().x[i];
    e.box().wrap(x);
    return x;
  }
  template <int D, class Get>
  static py::array_t<double> rows(const Engine<D>& e, Get get) {
    const Grains<D>& g = e.grains();
    py::array_t<double> a({static_cast<py::ssize_t>(g.size()), static_cast<py::ssize_t>(D)});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t k = 0; k < g.size(); ++k) {
      const Vec<D> v = get(k);
      for (int c = 0; c < D; ++c) m(static_cast<py::ssize_t>(g.id[k]), c) = v[c];
    }
    return a;
  }
  template <int D>
  static py::array_t<double> column(const Engine<D>& e, const std::vector<double>& values) {
    const Grains<D>& g = e.grains();
    py::array_t<double> a(static_cast<py::ssize_t>(g.size()));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t k = 0; k < g.size(); ++k) m(static_cast<py::ssize_t>(g.id[k])) = values[k];
    return a;
  }
  std::variant<std::unique_ptr<Engine<2>>, std::unique_ptr<Engine<3>>> e_;
};

/// `sedonset threshold` with these arguments; threshold.csv as a list of dicts.
py::list threshold(const ModConfig& cfg, const std::vector<double>& re_star, const std::string& out, int members,
                   int jobs, const std::vector<std::string>& extra) {
  cfg.validate();
  std::vector<std::string> args{"sedonset", "threshold", cfg.source(), "--quiet", "--no-plot"};
  for (const std::string& o : cfg.overrides()) args.insert(args.end(), {"--set", o});
  if (!re_star.empty()) {
    std::string list;
    for (double r : re_star) list += (list.empty() ? "" : ",") + fmt::format("{}", r);
    args.insert(args.end(), {"--re-star", list});
  }
  const std::string dir = out.empty() ? "runs/" + cfg.stem() + "-threshold" : out;
  args.insert(args.end(), {"--out", dir});
  if (members > 0) args.insert(args.end(), {"--members", std::to_string(members)});
  if (jobs > 0) args.insert(args.end(), {"--jobs", std::to_string(jobs)});
  args.insert(args.end(), extra.begin(), extra.end());
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream o, err;
  int code = 0;
  {
    py::gil_scoped_release free;
    code = cli_main(static_cast<int>(argv.size()), argv.data(), o, err);
  }
  if (code == 2) throw ConfigError(err.str());
  if (code != 0) throw std::runtime_error(fmt::format("sedonset threshold ended with exit {}: {}", code, err.str()));
  py::list rows;
  for (const auto& r : read_csv_table(std::filesystem::path(dir) / "threshold.csv")) {
    py::dict d;
    for (const auto& [k, v] : r) {
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (!v.empty() && end == v.c_str() + v.size())
        d[py::str(k)] = x;
      else
        d[py::str(k)] = v;
    }
    rows.append(d);
  }
  return rows;
}

}  // namespace

PYBIND11_MODULE(sedonset, m) {
  m.doc() = "sedonset: the onset and cessation of sediment motion in DEM beds sheared by a model fluid";
  m.attr("__version__") = SEDONSET_VERSION;
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError);

  py::class_<ModConfig>(m, "Config", "A config: a TOML file or a preset name, with overrides")
      .def(py::init<const std::string&, const py::dict&>(), py::arg("source"), py::arg("set") = py::dict(),
           "Reads a TOML file or a built-in preset (e.g. 'S-1-quick'); `set` overrides keys "
           "({'fluid.theta': 0.3}). Raises ConfigError when the source cannot be read.")
      .def_static("from_text", &ModConfig::from_text, py::arg("text"), py::arg("name") = "config",
                  py::arg("set") = py::dict(), "A config from TOML text")
      .def("set", &ModConfig::set, py::arg("key"), py::arg("value"), py::return_value_policy::reference_internal,
           "Overrides one key (section.key), as --set does; returns the config")
      .def("validate", &ModConfig::validate, "Raises ConfigError with every message the command line prints")
      .def("resolved", &ModConfig::resolved, "The resolved config.toml a run writes")
      .def("__getitem__", &ModConfig::get, "A resolved key's value")
      .def("values", &ModConfig::values, "Every resolved key and its value")
      .def_property_readonly("source", &ModConfig::source)
      .def_property_readonly("overrides", &ModConfig::overrides);

  m.def("run", &run, py::arg("config"), py::arg("out") = "", py::arg("threads") = 1, py::arg("resume") = false,
        "Runs one cessation or onset run into `out` (default runs/NAME) and returns "
        "{'dir', 'exit_code', 'summary', 'timeseries' | 'ramp', 'profiles'}: the summary as a dict, "
        "the CSV files as dicts of numpy arrays.");

  py::class_<ModEngine>(m, "Engine", "A bed of grains at its lattice start, stepped from Python")
      .def(py::init<const ModConfig&, int>(), py::arg("config"), py::arg("threads") = 1)
      .def("step", &ModEngine::step, py::arg("n") = 1, "Advances n time steps")
      .def_property_readonly("time", &ModEngine::time, "t0")
      .def_property_readonly("steps", &ModEngine::steps)
      .def_property_readonly("dim", &ModEngine::dim)
      .def("__len__", &ModEngine::size)
      .def("positions", &ModEngine::positions, "(N, dim) positions in the box, rows by grain id, D")
      .def("velocities", &ModEngine::velocities, "(N, dim) velocities by grain id, sqrt(g'D)")
      .def("phi", &ModEngine::phi, "local packing fraction of each grain (last refresh), by id")
      .def("diameters", &ModEngine::diameters, "grain diameters by id, D")
      .def("kinetic_energy", &ModEngine::kinetic_energy, "translational + rotational, m g' D");

  m.def("threshold", &threshold, py::arg("config"), py::arg("re_star") = std::vector<double>{}, py::arg("out") = "",
        py::arg("members") = 0, py::arg("jobs") = 0, py::arg("extra") = std::vector<std::string>{},
        "Runs `sedonset threshold` (resumes in `out` like the command line) and returns threshold.csv "
        "as a list of dicts, one per Re*.");
}
