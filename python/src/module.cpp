// _hopslope: the Python extension under the package `hopslope` (python/hopslope/, the
// documented API; docs/python.md). Everything here calls the code the command line runs:
// a run is run_scenario() checked by prepare_output() and reported by run_json(), exactly
// as `hopslope run --json`; compare, sweep and conformance are the commands themselves
// (cmd_compare, cmd_sweep, cmd_conformance) with their standard output captured, so their
// numbers, messages and files are the command line's byte for byte.
//
// The GIL is released for every run or command; SIGINT (Ctrl-C) is caught for its duration
// by a C-level handler that raises the run's stop flag (RunOptions::stop: the loop polls it
// every kStopCheckSamples samples), and the previous handler is put back afterwards.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstring>
#include <iostream>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "hopslope/commands.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/output.hpp"
#include "hopslope/params.hpp"
#include "hopslope/plugin.hpp"
#include "hopslope/report.hpp"
#include "hopslope/run_plan.hpp"
#include "hopslope/runner.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep_run.hpp"

namespace py = pybind11;
using nlohmann::json;

namespace {

// What the module owns for the life of the interpreter: the engines (built in, then those
// of load_plugin()) and the plugins loaded (never unloaded, as in the command line).
struct State {
  hopslope::EngineSet engines = hopslope::EngineSet::builtin();
  hopslope::PluginSet plugins;
  // Runs read `engines` (shared); load_plugin() changes it (exclusive).
  std::shared_mutex engines_mutex;
  // std::cout is redirected while a command runs: one command at a time does so.
  std::mutex cout_mutex;
};

// ---- Ctrl-C. A signal handler can reach no object but a static one: this pointer, set
// only while a call that installed the handler runs, is the module's one static. ----
std::atomic<std::atomic<int>*> g_sigint_target{nullptr};
static_assert(std::atomic<std::atomic<int>*>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "the SIGINT handler needs lock-free atomics");

extern "C" void store_sigint(int sig) {
  if (std::atomic<int>* t = g_sigint_target.load()) {
    int expected = 0;
    t->compare_exchange_strong(expected, sig);
  }
}

bool on_main_thread() {
  py::module_ threading = py::module_::import("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

// Installs store_sigint for SIGINT while it lives, if called on the main thread (the only
// thread Python delivers signals to) and no other call holds it; restores the previous
// handler (Python's) after. Construct it with the GIL held.
class SigintGuard {
 public:
  explicit SigintGuard(std::atomic<int>* flag) {
    if (!on_main_thread()) return;
    std::atomic<int>* expected = nullptr;
    if (!g_sigint_target.compare_exchange_strong(expected, flag)) return;
    struct sigaction sa {};
    sa.sa_handler = store_sigint;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    if (sigaction(SIGINT, &sa, &old_) != 0) {
      g_sigint_target.store(nullptr);
      return;
    }
    installed_ = true;
  }
  ~SigintGuard() {
    if (!installed_) return;
    sigaction(SIGINT, &old_, nullptr);
    g_sigint_target.store(nullptr);
  }
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;

 private:
  struct sigaction old_ {};
  bool installed_ = false;
};

// Captures std::cout (what a command prints: its JSON) while it lives.
class CoutCapture {
 public:
  CoutCapture() : old_(std::cout.rdbuf(buf_.rdbuf())) {}
  ~CoutCapture() { std::cout.rdbuf(old_); }
  CoutCapture(const CoutCapture&) = delete;
  CoutCapture& operator=(const CoutCapture&) = delete;
  std::string text() const { return buf_.str(); }

 private:
  std::ostringstream buf_;
  std::streambuf* old_;
};

// A JSON value as Python objects: numbers keep their bits (a double is a float, an
// integer an int), objects are dicts in the JSON's key order.
py::object to_python(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return py::none();
    case json::value_t::boolean: return py::bool_(j.get<bool>());
    case json::value_t::number_integer: return py::int_(j.get<long long>());
    case json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case json::value_t::number_float: return py::float_(j.get<double>());
    case json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case json::value_t::array: {
      py::list l;
      for (const json& v : j) l.append(to_python(v));
      return l;
    }
    case json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    default: return py::none();
  }
}

// The trajectory as the CLI's trajectory.csv writes it (trajectory_csv), read back into one
// array per column: the CSV's numbers are the shortest text of each double, so reading
// them gives the same bits.
py::dict trajectory_arrays(const hopslope::RunResult& r) {
  const std::string csv = hopslope::trajectory_csv(r);
  std::vector<std::string> names;
  std::size_t pos = csv.find('\n');
  {
    std::string header = csv.substr(0, pos);
    std::size_t a = 0;
    while (true) {
      const std::size_t c = header.find(',', a);
      names.push_back(header.substr(a, c == std::string::npos ? std::string::npos : c - a));
      if (c == std::string::npos) break;
      a = c + 1;
    }
  }
  std::vector<std::vector<double>> cols(names.size());
  for (auto& c : cols) c.reserve(r.trajectory.size());
  const char* p = csv.data() + pos + 1;
  const char* end = csv.data() + csv.size();
  while (p < end) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      double v = 0.0;
      const auto res = std::from_chars(p, end, v);
      if (res.ec != std::errc()) throw std::runtime_error("trajectory: unreadable number in column " + names[i]);
      cols[i].push_back(v);
      p = res.ptr + 1;  // past ',' or '\n'
    }
  }
  py::dict d;
  for (std::size_t i = 0; i < names.size(); ++i) {
    py::array_t<double> a(static_cast<py::ssize_t>(cols[i].size()));
    if (!cols[i].empty()) std::memcpy(a.mutable_data(), cols[i].data(), cols[i].size() * sizeof(double));
    d[py::str(names[i])] = std::move(a);
  }
  return d;
}

// ---- The scenario. ----
hopslope::Scenario load(const std::string& name_or_path) { return hopslope::load_scenario(name_or_path); }

// ---- One run, as `hopslope run --json` makes it. ----
py::dict run(State& st, const hopslope::Scenario& scenario, const std::string& engine, const std::string& control,
             bool trajectory, bool yes) {
  hopslope::Scenario sc = scenario;
  if (!control.empty()) {
    hopslope::set_param(sc, "control", control);
    hopslope::validate(sc);
  }
  std::atomic<int> stop{0};
  hopslope::RunResult r;
  json j;
  {
    SigintGuard guard(&stop);
    py::gil_scoped_release release;
    std::shared_lock lock(st.engines_mutex);
    hopslope::cli::CommonArgs common;
    common.engines = &st.engines;
    common.yes = yes;
    common.stop = &stop;
    hopslope::RunPlan plan;
    plan.add({engine, sc.control.mode, sc.initial.tilt_deg, ""}, sc, trajectory);
    hopslope::cli::prepare_output(common, plan);  // the command line's checks; no folder (no --out)
    hopslope::RunOptions opts;
    opts.record_trajectory = trajectory;
    opts.stop = &stop;
    opts.engines = &st.engines;
    r = hopslope::run_scenario(sc, engine, opts);
    j = hopslope::run_json(r);
  }
  py::dict out;
  out["metrics"] = to_python(j);
  out["status"] = hopslope::to_string(r.status);
  out["status_reason"] = r.status_reason;
  out["signal"] = stop.load();
  py::dict settings;
  for (const hopslope::EngineSetting& s : r.settings) settings[py::str(s.key)] = py::str(s.value);
  out["settings"] = settings;
  py::dict notes;
  for (const hopslope::EngineSetting& s : r.settings) notes[py::str(s.key)] = py::str(s.note);
  out["setting_notes"] = notes;
  out["trajectory"] = trajectory ? py::object(trajectory_arrays(r)) : py::object(py::none());
  return out;
}

// A command with its std::cout captured; returns (exit status, what it printed).
template <class F>
py::tuple command(State& st, F&& f) {
  std::atomic<int> stop{0};
  int rc = 0;
  std::string text;
  {
    SigintGuard guard(&stop);
    py::gil_scoped_release release;
    std::shared_lock lock(st.engines_mutex);
    std::lock_guard cout_lock(st.cout_mutex);
    CoutCapture capture;
    rc = f(&stop);
    text = capture.text();
  }
  return py::make_tuple(rc, text);
}

}  // namespace

PYBIND11_MODULE(_hopslope, m) {
  m.doc() = "hopslope's extension module; use the package `hopslope` (docs/python.md).";
  auto* state = new State;
  m.add_object("_state", py::capsule(state, [](void* p) { delete static_cast<State*>(p); }));

  // ParamError (bad input: the command line's exit 2) is a ValueError whose message is the
  // command line's line after "hopslope: bad input: ", "<parameter>: <why>"; `.key` names the parameter.
  // The classes are attributes of the module (no static Python object outlives the
  // interpreter); the translator looks them up there.
  py::exception<hopslope::ParamError>(m, "ParamError", PyExc_ValueError);
  py::exception<hopslope::OutputError>(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hopslope::ParamError& e) {
      const py::object cls = py::module_::import("hopslope._hopslope").attr("ParamError");
      py::object err = cls(py::str(e.what()));
      err.attr("key") = py::str(e.key());
      PyErr_SetObject(cls.ptr(), err.ptr());
    } catch (const hopslope::OutputError& e) {
      const py::object cls = py::module_::import("hopslope._hopslope").attr("OutputError");
      PyErr_SetString(cls.ptr(), e.what());
    } catch (const hopslope::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  py::class_<hopslope::Scenario>(m, "_Scenario")
      .def(py::init(&load), py::arg("name_or_path"))
      .def("copy", [](const hopslope::Scenario& s) { return hopslope::Scenario(s); })
      .def("set_text", [](hopslope::Scenario& s, const std::string& k, const std::string& v) { hopslope::set_param(s, k, v); })
      .def("set_number", [](hopslope::Scenario& s, const std::string& k, double v) { return hopslope::set_number_param(s, k, v); })
      .def("get", [](const hopslope::Scenario& s, const std::string& k) { return hopslope::get_param(s, k); })
      .def("validate", [](const hopslope::Scenario& s) { hopslope::validate(s); })
      .def("params", [](const hopslope::Scenario& s) { return to_python(hopslope::params_json(s)); })
      .def("name", [](const hopslope::Scenario& s) { return s.name; });

  m.def("builtin_scenarios", &hopslope::builtin_scenarios);

  m.def("params", [state](const hopslope::Scenario& sc) {
    py::list rows;
    for (const hopslope::ParamInfo& p : hopslope::param_table()) {
      py::dict d;
      d["key"] = p.key;
      d["unit"] = p.unit;
      d["value"] = hopslope::get_param(sc, p.key);
      d["range"] = hopslope::param_bounds_text(p);
      d["meaning"] = p.doc;
      rows.append(d);
    }
    std::shared_lock lock(state->engines_mutex);
    for (const hopslope::EngineInfo& e : state->engines.engines())
      for (const hopslope::OptionSpec& o : e.options) {
        py::dict d;
        d["key"] = std::string(e.name) + "." + o.key;
        d["unit"] = o.unit;
        d["value"] = hopslope::option_default_text(o);
        d["range"] = hopslope::option_bounds_text(o);
        d["meaning"] = o.note;
        rows.append(d);
      }
    return rows;
  });

  m.def("engines", [state]() {
    py::list rows;
    std::shared_lock lock(state->engines_mutex);
    for (const hopslope::EngineInfo& e : state->engines.engines()) {
      py::dict d;
      d["name"] = e.name;
      d["description"] = e.description;
      d["three_d"] = e.capabilities.three_d;
      const std::string& origin = state->engines.origin(e.name);
      d["origin"] = origin.empty() ? std::string("built-in") : origin;
      py::list settings;
      for (const hopslope::OptionSpec& o : e.options) settings.append(std::string(e.name) + "." + o.key);
      d["settings"] = settings;
      rows.append(d);
    }
    return rows;
  });

  m.def("load_plugin", [state](const std::string& spec) {
    py::gil_scoped_release release;  // waits for running calls to finish, letting them end
    std::unique_lock lock(state->engines_mutex);
    const std::vector<std::string> loaded = hopslope::cli::load_plugins({spec}, {}, state->plugins, state->engines);
    return loaded.empty() ? std::string() : loaded.front();
  }, py::arg("spec"));

  m.def("set_install_plugin_dir", [state](const std::string& dir) {
    std::unique_lock lock(state->engines_mutex);
    state->plugins.set_install_plugin_dir(dir);
  });

  m.def("run", [state](const hopslope::Scenario& sc, const std::string& engine, const std::string& control, bool trajectory,
                       bool yes) { return run(*state, sc, engine, control, trajectory, yes); },
        py::arg("scenario"), py::arg("engine"), py::arg("control"), py::arg("trajectory"), py::arg("yes"));

  m.def("compare", [state](const std::string& scenario, const std::vector<std::string>& sets,
                           const std::vector<std::string>& engines, const std::vector<double>& tilts, int jobs,
                           const std::string& out, bool plots, bool yes) {
    return command(*state, [&](const std::atomic<int>* stop) {
      hopslope::cli::CompareArgs a;
      a.common.scenario = scenario;
      a.common.sets = sets;
      a.common.json = true;
      a.common.out = out;
      a.common.plots = plots;
      a.common.jobs = jobs;
      a.common.yes = yes;
      a.common.stop = stop;
      a.common.engines = &state->engines;
      a.common.argv = {"hopslope.compare"};
      a.engines = engines;
      if (!tilts.empty()) a.tilts_deg = tilts;
      return hopslope::cli::cmd_compare(a);
    });
  });

  m.def("sweep", [state](const std::string& spec, const std::vector<std::string>& engines, int jobs,
                         const std::string& out, bool resume, bool yes, const std::string& shard,
                         const std::string& isolate, bool plots) {
    return command(*state, [&](const std::atomic<int>* stop) {
      hopslope::sweep::SweepArgs a;
      a.spec = spec;
      a.engines = engines;
      a.engine_set = &state->engines;
      a.jobs = jobs;
      a.out = out;
      a.resume = resume;
      a.yes = yes;
      a.plots = plots;
      a.stop = stop;
      if (!shard.empty()) {
        a.shard_text = shard;
        hopslope::sweep::parse_shard(shard, a.shard_k, a.shard_n);
      }
      if (!isolate.empty()) {
        a.isolate_text = isolate;
        a.isolate = hopslope::parse_isolate_mode(isolate, "isolate");
      }
      return hopslope::sweep::cmd_sweep(a);
    });
  });

  m.def("conformance", [state](const std::string& engine, const std::vector<std::string>& checks,
                               const std::vector<std::string>& sets) {
    return command(*state, [&](const std::atomic<int>* stop) {
      hopslope::cli::ConformanceArgs a;
      a.engine = engine;
      a.checks = checks;
      a.common.sets = sets;
      a.common.json = true;
      a.common.stop = stop;
      a.common.engines = &state->engines;
      return hopslope::cli::cmd_conformance(a);
    });
  });

  m.attr("kStopCheckSamples") = hopslope::kStopCheckSamples;
}
