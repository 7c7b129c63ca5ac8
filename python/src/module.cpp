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
#include <cmath>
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

#include "hopslope/atan2.hpp"
#include "hopslope/commands.hpp"
#include "hopslope/controller.hpp"
#include "hopslope/hop_cycle.hpp"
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
  hopslope::ControllerSet controllers = hopslope::ControllerSet::builtin();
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

// ---- Controllers written in Python (hopslope.Controller): the adapter the run loop calls. ----

// The GIL while a run goes: released for the run, taken back by a Python controller only
// around its Python calls (PyEval_RestoreThread / PyEval_SaveThread on this thread state).
class ReleasedGil {
 public:
  ReleasedGil() : ts_(PyEval_SaveThread()) {}
  ~ReleasedGil() { PyEval_RestoreThread(ts_); }
  ReleasedGil(const ReleasedGil&) = delete;
  ReleasedGil& operator=(const ReleasedGil&) = delete;
  PyThreadState* take() { PyEval_RestoreThread(ts_); return ts_; }
  void give() { ts_ = PyEval_SaveThread(); }

 private:
  PyThreadState* ts_;
};

// Holds the GIL for one scope on the run's thread (a no-op without a released GIL).
class HeldGil {
 public:
  explicit HeldGil(ReleasedGil* g) : g_(g) { if (g_ != nullptr) g_->take(); }
  ~HeldGil() { if (g_ != nullptr) g_->give(); }
  HeldGil(const HeldGil&) = delete;
  HeldGil& operator=(const HeldGil&) = delete;

 private:
  ReleasedGil* g_;
};

// The pending Python exception as one line: "TypeName: message"; clears it.
std::string python_error_text() {
  PyObject *type = nullptr, *value = nullptr, *tb = nullptr;
  PyErr_Fetch(&type, &value, &tb);
  PyErr_NormalizeException(&type, &value, &tb);
  std::string text = type != nullptr ? reinterpret_cast<PyTypeObject*>(type)->tp_name : "error";
  if (value != nullptr) {
    if (PyObject* s = PyObject_Str(value)) {
      if (const char* c = PyUnicode_AsUTF8(s)) {
        if (*c != '\0') text += std::string(": ") + c;
      }
      Py_DECREF(s);
    }
  }
  PyErr_Clear();
  Py_XDECREF(type);
  Py_XDECREF(value);
  Py_XDECREF(tb);
  return hopslope::printable(text, 400);
}

// The observation a Python controller's command() gets: one object per run, updated in
// place before each call (no allocation per call but the values it reads).
struct PyObservation {
  hopslope::Observation obs;
};

py::tuple vec3(const hopslope::Vec3& v) { return py::make_tuple(hopslope::x_of(v), hopslope::y_of(v), hopslope::z_of(v)); }

class PyController final : public hopslope::Controller {
 public:
  // `self`: the hopslope.Controller instance. Reads its rate, its methods and which of the
  // optional ones it overrides (with the GIL held, before the run).
  PyController(py::object self, std::string name, ReleasedGil** gil, const hopslope::Scenario& sc)
      : self_(std::move(self)), name_(std::move(name)), gil_(gil), cycle_(hopslope::hop_cycle_def(sc)) {
    const py::object rate = self_.attr("rate_hz");
    if (!py::isinstance<py::float_>(rate) && !py::isinstance<py::int_>(rate))
      throw py::type_error("controller.rate_hz: must be a number (Hz; 0 = every sample), got " +
                           std::string(py::str(py::type::of(rate).attr("__name__"))));
    rate_ = rate.cast<double>();
    if (!(rate_ >= 0.0) || !std::isfinite(rate_))
      throw hopslope::ParamError("controller.rate_hz", "must be a finite number >= 0 (0 = every sample), got " +
                                                          hopslope::format_double(rate_));
    command_ = self_.attr("command");
    py::module_ hs = py::module_::import("hopslope");
    const py::object base = hs.attr("Controller");
    const auto overrides = [&](const char* method) {
      return !py::type::of(self_).attr(method).is(base.attr(method));
    };
    if (overrides("reset")) reset_ = self_.attr("reset");
    if (overrides("on_event")) {
      on_event_ = self_.attr("on_event");
      hop_event_ = hs.attr("HopEvent");
    }
    if (overrides("telemetry")) telemetry_ = self_.attr("telemetry");
    if (overrides("settings")) settings_ = self_.attr("settings");
    // Owned by Python: a controller that keeps `obs` past the run keeps a valid object.
    view_obj_ = py::cast(PyObservation{}, py::return_value_policy::move);
    view_ = view_obj_.cast<PyObservation*>();
  }

  double rate_hz() const override { return rate_; }

  hopslope::Actuation command(const hopslope::Observation& obs) override {
    const HeldGil held(*gil_);
    view_->obs = obs;
    if (!started_) {
      started_ = true;
      if (reset_) call0(reset_, "reset()");
    }
    if (on_event_) {
      const hopslope::HopEvent ev = cycle_.update(obs);
      if (ev != hopslope::HopEvent::none) {
        py::object e;
        try {
          e = hop_event_(event_name(ev), obs.time_s);
        } catch (py::error_already_set& x) {
          throw hopslope::ControllerError("python controller '" + name_ + "': on_event(): " + one_line(x.what()));
        }
        PyObject* r = PyObject_CallOneArg(on_event_.ptr(), e.ptr());
        if (r == nullptr) throw hopslope::ControllerError("python controller '" + name_ + "': on_event() raised " + python_error_text());
        Py_DECREF(r);
      }
    }
    PyObject* r = PyObject_CallOneArg(command_.ptr(), view_obj_.ptr());
    if (r == nullptr) throw hopslope::ControllerError("python controller '" + name_ + "': command() raised " + python_error_text());
    hopslope::Actuation a;
    std::string why = actuation_of(r, a);
    Py_DECREF(r);
    if (!why.empty()) throw hopslope::ControllerError("python controller '" + name_ + "': command() " + why);
    return a;
  }

  std::vector<hopslope::ControllerValue> telemetry() const override {
    std::vector<hopslope::ControllerValue> out;
    if (!telemetry_) return out;
    const HeldGil held(*gil_);
    try {
      const py::object t = telemetry_();
      if (!py::isinstance<py::dict>(t)) throw hopslope::ControllerError("telemetry() must return a dict of name -> number");
      for (auto [k, v] : py::reinterpret_borrow<py::dict>(t)) {
        const std::string key = py::str(k);
        if (py::isinstance<py::bool_>(v) || py::isinstance<py::int_>(v)) {
          out.push_back({key, static_cast<double>(v.cast<long long>()), true, ""});
        } else if (py::isinstance<py::float_>(v)) {
          out.push_back({key, v.cast<double>(), false, ""});
        } else {
          throw hopslope::ControllerError("telemetry() value of '" + key + "' is not a number");
        }
      }
    } catch (py::error_already_set& e) {
      throw hopslope::ControllerError("telemetry() raised " + one_line(e.what()));
    }
    return out;
  }

  std::vector<hopslope::EngineSetting> settings() const override {
    std::vector<hopslope::EngineSetting> out;
    if (!settings_) return out;
    const HeldGil held(*gil_);
    try {
      const py::object s = settings_();
      if (!py::isinstance<py::dict>(s)) throw hopslope::ControllerError("settings() must return a dict of key -> value");
      for (auto [k, v] : py::reinterpret_borrow<py::dict>(s)) {
        std::string value = py::isinstance<py::float_>(v) ? hopslope::format_double(v.cast<double>()) : std::string(py::str(v));
        out.push_back({name_ + "." + std::string(py::str(k)), value, ""});
      }
    } catch (py::error_already_set& e) {
      throw hopslope::ControllerError("settings() raised " + one_line(e.what()));
    }
    return out;
  }

 private:
  static const char* event_name(hopslope::HopEvent e) {
    switch (e) {
      case hopslope::HopEvent::touchdown: return "touchdown";
      case hopslope::HopEvent::loaded: return "loaded";
      case hopslope::HopEvent::liftoff: return "liftoff";
      case hopslope::HopEvent::bounce: return "bounce";
      case hopslope::HopEvent::fall: return "fall";
      default: return "none";
    }
  }
  static std::string one_line(std::string s) {
    const auto nl = s.find('\n');
    if (nl != std::string::npos) s.resize(nl);
    return hopslope::printable(s, 400);
  }
  void call0(const py::object& f, const char* what) {
    PyObject* r = PyObject_CallNoArgs(f.ptr());
    if (r == nullptr) throw hopslope::ControllerError("python controller '" + name_ + "': " + what + " raised " + python_error_text());
    Py_DECREF(r);
  }
  // The actuation from command()'s result: 3 finite numbers (fx, fy, fz), N on the body.
  static std::string actuation_of(PyObject* r, hopslope::Actuation& a) {
    PyObject* seq = PySequence_Fast(r, "");
    if (seq == nullptr) {
      PyErr_Clear();
      return std::string("returned a ") + Py_TYPE(r)->tp_name +
             ": it must return 3 numbers (fx, fy, fz), the force on the body in N";
    }
    const Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    if (n != 3) {
      Py_DECREF(seq);
      return std::string("returned a ") + Py_TYPE(r)->tp_name + " of " + std::to_string(n) +
             " items: it must return 3 numbers (fx, fy, fz), the force on the body in N";
    }
    PyObject** items = PySequence_Fast_ITEMS(seq);
    double f[3];
    static constexpr const char* kNames[3] = {"fx", "fy", "fz"};
    for (int i = 0; i < 3; ++i) {
      PyObject* x = items[i];
      if (PyFloat_CheckExact(x)) {
        f[i] = PyFloat_AS_DOUBLE(x);
      } else if (PyBool_Check(x) || !PyNumber_Check(x)) {
        const std::string type = Py_TYPE(x)->tp_name;
        Py_DECREF(seq);
        return std::string("returned a ") + type + " as " + kNames[i] + ": each of fx, fy, fz must be a number (N)";
      } else {
        f[i] = PyFloat_AsDouble(x);
        if (f[i] == -1.0 && PyErr_Occurred()) {
          const std::string type = Py_TYPE(x)->tp_name;
          PyErr_Clear();
          Py_DECREF(seq);
          return std::string("returned a ") + type + " as " + kNames[i] + ": each of fx, fy, fz must be a number (N)";
        }
      }
      if (!std::isfinite(f[i])) {
        Py_DECREF(seq);
        return std::string("returned ") + hopslope::format_double(f[i]) + " as " + kNames[i] +
               ": each of fx, fy, fz must be a finite number (N)";
      }
    }
    Py_DECREF(seq);
    a.force_on_body_N = hopslope::Vec3{f[0], f[1], f[2]};
    return "";
  }

  py::object self_;
  std::string name_;
  ReleasedGil** gil_;
  double rate_ = 0.0;
  py::object command_, reset_, on_event_, hop_event_, telemetry_, settings_;
  py::object view_obj_;
  PyObservation* view_ = nullptr;  // view_obj_'s C++ object
  hopslope::HopCycle cycle_;
  bool started_ = false;
};

// ---- The scenario. ----
hopslope::Scenario load(const std::string& name_or_path) { return hopslope::load_scenario(name_or_path); }

// ---- One run, as `hopslope run --json` makes it; with `controller` (a hopslope.Controller)
// the run uses it instead of the scenario's controller (RunOptions::controller). ----
py::dict run(State& st, const hopslope::Scenario& scenario, const std::string& engine, const std::string& control,
             bool trajectory, bool yes, const py::object& controller) {
  hopslope::Scenario sc = scenario;
  if (!control.empty()) {
    hopslope::set_param(sc, "control", control);
    hopslope::validate(sc);
  }
  std::atomic<int> stop{0};
  hopslope::RunResult r;
  json j;
  ReleasedGil* gil = nullptr;
  std::unique_ptr<PyController> py_controller;
  std::string controller_name;
  if (!controller.is_none()) {
    const py::object name = controller.attr("name");
    if (!py::isinstance<py::str>(name))
      throw py::type_error("controller.name: must be a str (got " + std::string(py::str(py::type::of(name).attr("__name__"))) + ")");
    controller_name = name.cast<std::string>();
    py_controller = std::make_unique<PyController>(controller, controller_name, &gil, sc);
  }
  {
    SigintGuard guard(&stop);
    ReleasedGil released;
    gil = &released;
    std::shared_lock lock(st.engines_mutex);
    hopslope::cli::CommonArgs common;
    common.engines = &st.engines;
    common.controllers = &st.controllers;
    common.yes = yes;
    common.stop = &stop;
    hopslope::RunPlan plan;
    plan.add({engine, sc.control.mode, sc.initial.tilt_deg, "", sc.controller}, sc, trajectory);
    hopslope::cli::prepare_output(common, plan);  // the command line's checks; no folder (no --out)
    hopslope::RunOptions opts;
    opts.record_trajectory = trajectory;
    opts.stop = &stop;
    opts.engines = &st.engines;
    opts.controllers = &st.controllers;
    if (py_controller) {
      opts.controller = py_controller.get();
      opts.controller_name = controller_name;
    }
    r = hopslope::run_scenario(sc, engine, opts);
    j = hopslope::run_json(r);
    gil = nullptr;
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
    const std::vector<std::string> loaded = hopslope::cli::load_plugins({spec}, {}, state->plugins, state->engines, &state->controllers);
    return loaded.empty() ? std::string() : loaded.front();
  }, py::arg("spec"));

  m.def("set_install_plugin_dir", [state](const std::string& dir) {
    std::unique_lock lock(state->engines_mutex);
    state->plugins.set_install_plugin_dir(dir);
  });

  m.def("run", [state](const hopslope::Scenario& sc, const std::string& engine, const std::string& control, bool trajectory,
                       bool yes, const py::object& controller) {
    return run(*state, sc, engine, control, trajectory, yes, controller);
  }, py::arg("scenario"), py::arg("engine"), py::arg("control"), py::arg("trajectory"), py::arg("yes"), py::arg("controller"));

  m.def("controllers", [state]() {
    py::list rows;
    std::shared_lock lock(state->engines_mutex);
    for (const hopslope::ControllerInfo& c : state->controllers.controllers()) {
      py::dict d;
      d["name"] = c.name;
      d["description"] = c.description;
      const std::string& origin = state->controllers.origin(c.name);
      d["origin"] = origin.empty() ? std::string("built-in") : origin;
      py::list settings;
      for (const hopslope::OptionSpec& o : c.options) {
        py::dict row;
        row["key"] = std::string(c.name) + "." + o.key;
        row["unit"] = o.unit;
        row["default"] = hopslope::option_default_text(o);
        row["range"] = hopslope::option_bounds_text(o);
        row["meaning"] = o.note;
        settings.append(row);
      }
      d["settings"] = settings;
      rows.append(d);
    }
    return rows;
  });

  // The project's atan2 (hopslope/atan2.hpp): the leg angle of every engine and controller.
  m.def("leg_atan2", &hopslope::atan2_dd, py::arg("y"), py::arg("x"));

  py::class_<PyObservation>(m, "Observation")
      .def_property_readonly("time_s", [](const PyObservation& o) { return o.obs.time_s; })
      .def_property_readonly("stance", [](const PyObservation& o) { return o.obs.phase == hopslope::ContactPhase::stance; })
      .def_property_readonly("state", [](const PyObservation& o) {
        const hopslope::HopperState& s = o.obs.state;
        const double v[12] = {hopslope::x_of(s.body_pos_m), hopslope::y_of(s.body_pos_m), hopslope::z_of(s.body_pos_m),
                              hopslope::x_of(s.body_vel_m_s), hopslope::y_of(s.body_vel_m_s), hopslope::z_of(s.body_vel_m_s),
                              hopslope::x_of(s.foot_pos_m), hopslope::y_of(s.foot_pos_m), hopslope::z_of(s.foot_pos_m),
                              hopslope::x_of(s.foot_vel_m_s), hopslope::y_of(s.foot_vel_m_s), hopslope::z_of(s.foot_vel_m_s)};
        PyObject* t = PyTuple_New(12);
        if (t == nullptr) throw py::error_already_set();
        for (Py_ssize_t i = 0; i < 12; ++i) PyTuple_SET_ITEM(t, i, PyFloat_FromDouble(v[i]));
        return py::reinterpret_steal<py::tuple>(t);
      })
      .def_property_readonly("body_pos_m", [](const PyObservation& o) { return vec3(o.obs.state.body_pos_m); })
      .def_property_readonly("body_vel_m_s", [](const PyObservation& o) { return vec3(o.obs.state.body_vel_m_s); })
      .def_property_readonly("foot_pos_m", [](const PyObservation& o) { return vec3(o.obs.state.foot_pos_m); })
      .def_property_readonly("foot_vel_m_s", [](const PyObservation& o) { return vec3(o.obs.state.foot_vel_m_s); })
      .def("__repr__", [](const PyObservation& o) {
        return "<hopslope.Observation t=" + hopslope::format_double(o.obs.time_s) +
               (o.obs.phase == hopslope::ContactPhase::stance ? " stance>" : " flight>");
      });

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
      a.common.controllers = &state->controllers;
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
      a.controller_set = &state->controllers;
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
      a.common.controllers = &state->controllers;
      return hopslope::cli::cmd_conformance(a);
    });
  });

  m.attr("kStopCheckSamples") = hopslope::kStopCheckSamples;
}
