#include "hopslope/commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "hopslope/batch.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/engine_options.hpp"
#include "hopslope/output.hpp"
#include "hopslope/report.hpp"
#include "hopslope/run_plan.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/sweep_run.hpp"
#include "hopslope/trajectory_file.hpp"
#include "hopslope/text.hpp"

namespace hopslope::cli {

using nlohmann::json;

namespace {

Scenario scenario_from(const CommonArgs& c) {
  Scenario sc = load_scenario(c.scenario);
  apply_overrides(sc, c.sets);
  return sc;
}

// A trajectory row is ~100 bytes in memory and ~200 in its CSV: 2e7 rows is ~2 GB/4 GB.
constexpr double kMaxTrajectoryRows = 2e7;

// Refuses runs too long to start without confirmation and trajectories too large to
// keep in memory.
void check_run_size(const Scenario& sc, const CommonArgs& c, bool records_trajectory) {
  const double samples = sc.sim.duration_s / sc.sim.dt_s;
  // A run shorter than one sample is refused rather than rounded up to one.
  if (sc.sim.duration_s < sc.sim.dt_s)
    throw ParamError("duration_s", "is shorter than one sample (dt_s = " + format_double(sc.sim.dt_s) +
                                       " s): no run to make");
  if (samples > kMaxSamplesUnconfirmed && !c.yes) {
    throw ParamError("duration_s", format_double(std::round(samples)) + " samples (duration_s / dt_s) is more than " +
                                       format_double(kMaxSamplesUnconfirmed) + " per run; add --yes to run it");
  }
  if (records_trajectory && samples / sc.sim.trajectory_decimation > kMaxTrajectoryRows) {
    throw ParamError("decimation", "the trajectory would keep " +
                                       format_double(std::round(samples / sc.sim.trajectory_decimation)) +
                                       " rows, more than " + format_double(kMaxTrajectoryRows) +
                                       "; raise decimation (every Nth sample is kept)");
  }
}

}  // namespace

// Everything a command checks before its first run, then its result folder, in this
// order: every controller of the plan exists and accepts its settings, and every
// "<prefix>.<key>" setting names an engine or a controller of the plan; every engine of the plan exists and accepts its scenario's engine settings;
// no engine setting names an engine outside the run (it would be ignored); no run is too
// long without --yes or records too long a trajectory; and --out is opened (its lock
// taken, its temporary folder created), so that a folder that cannot be written, or one
// another hopslope is writing, fails before the runs instead of after them.

std::unique_ptr<ResultFolder> prepare_output(const CommonArgs& c, const RunPlan& plan) {
  if (c.trajectory_format == "hdf5" && !hdf5_available())
    throw ParamError("--trajectory-format", "hdf5: this build of hopslope has no HDF5 (build it with libhdf5-dev installed "
                                            "and HOPSLOPE_HDF5=AUTO or ON), use csv");
  const EngineSet& es = engines_of(c);
  const ControllerSet& cs = controllers_of(c);
  std::vector<std::string> controllers;
  for (const RunRequest& r : plan.requests()) {
    if (std::find(controllers.begin(), controllers.end(), r.scenario.controller) != controllers.end()) continue;
    controllers.push_back(r.scenario.controller);
    if (es.find(r.scenario.controller) != nullptr)
      throw ParamError("controller", "'" + r.scenario.controller + "' is an engine, not a controller (controllers: " + cs.names() + ")");
    if (cs.find(r.scenario.controller) == nullptr) cs.create(r.scenario.controller, ModelPtr());  // throws, listing them
  }
  for (const RunRequest& r : plan.requests()) cs.check_settings(r.scenario, es, controllers);
  for (const std::string& name : controllers)
    for (const RunRequest& r : plan.requests())
      if (r.scenario.controller == name) {
        cs.create(name, make_model(r.scenario));  // a bad "<controller>.<key>" setting
        break;
      }
  std::vector<std::string> engines;
  for (const RunRequest& r : plan.requests()) {
    if (std::find(engines.begin(), engines.end(), r.engine) != engines.end()) continue;
    engines.push_back(r.engine);
    es.create(r.engine, make_model(r.scenario));  // throws for an unknown engine (listing them) or a bad setting
  }
  for (const RunRequest& r : plan.requests()) es.check_settings_in_run(r.scenario, engines);
  for (const RunRequest& r : plan.requests()) check_run_size(r.scenario, c, r.record_trajectory);
  return c.out.empty() ? nullptr : std::make_unique<ResultFolder>(c.out, c.stop);
}

namespace {

std::string dump(const json& j) { return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n"; }

// Interrupted runs stop the whole command: nothing is published.
void throw_if_interrupted(const RunPlan& plan, const CommonArgs& c) {
  throw_if_stopped(c.stop);
  for (const RunResult& r : plan.results())
    if (r.status == RunStatus::interrupted) throw Interrupted(c.stop != nullptr ? c.stop->load() : 0);
}

// tools/report_html.py STAGING: report.html from what the folder holds (after the plots,
// which it inlines). Nothing with --no-plots.
void draw_report_html(ResultFolder& out, const CommonArgs& c, const Scenario& sc) {
  if (!c.plots) return;
  out.draw("report_html.py",
           {out.staging_path(), "--slope-deg", format_double(sc.ground.slope_deg), "--heading-deg",
            format_double(sc.ground.slope_heading_deg)},
           "report.html");
}

// tools/plot.py KIND --out STAGING --slope-deg PHI CSV..., then report.html.
void plot_trajectories(ResultFolder& out, const CommonArgs& c, const char* kind, const Scenario& sc,
                       const std::vector<std::string>& csv_files) {
  std::vector<std::string> args{kind,         "--out",          out.staging_path(), "--slope-deg", format_double(sc.ground.slope_deg),
                                "--heading-deg", format_double(sc.ground.slope_heading_deg), "--format", c.plot_format};
  for (const std::string& f : csv_files) args.push_back(out.staging_path() + "/" + f);
  if (!c.plots) return;
  out.draw("plot.py", args, "plots");
  draw_report_html(out, c, sc);
}

// ",paths.png,drift.png[,top.png],report.html" for the "wrote" line, "" with --no-plots.
std::string plot_files(const CommonArgs& c, const Scenario& sc) {
  if (!c.plots) return "";
  const std::string ext = "." + c.plot_format;
  return ",paths" + ext + ",drift" + ext + (runs_in_3d(sc) ? ",top" + ext : std::string()) + ",report.html";
}

int jobs_of(const CommonArgs& c) { return c.jobs > 0 ? c.jobs : default_jobs(); }

bool progress_wanted(bool json_mode) { return !json_mode || isatty(STDERR_FILENO) != 0; }

// A run's trajectory file, STEM.csv or STEM.h5 (--trajectory-format), written into `out`;
// returns its name. The HDF5 file carries the provenance of the run's JSON as attributes.
std::string write_trajectory(ResultFolder& out, const CommonArgs& c, const std::string& stem, const RunResult& r,
                             const std::string& label = "") {
  if (c.trajectory_format != "hdf5") {
    out.write(stem + ".csv", csv_provenance(provenance_json(c, "hopslope-trajectory-1")) + trajectory_csv(r));
    return stem + ".csv";
  }
  const json prov = provenance_json(c, "hopslope-trajectory-hdf5-1");
  std::vector<std::pair<std::string, std::string>> attrs;
  for (const char* k : {"schema", "hopslope_version", "commit", "date_utc", "host"}) attrs.emplace_back(k, prov[k].get<std::string>());
  attrs.emplace_back("scenario", r.scenario.name);
  attrs.emplace_back("engine", r.engine);
  attrs.emplace_back("controller", r.controller);
  attrs.emplace_back("mode", to_string(r.scenario.control.mode));
  attrs.emplace_back("status", to_string(r.status));
  if (!label.empty()) attrs.emplace_back("label", label);
  out.write(stem + ".h5", trajectory_hdf5(r, attrs, c.argv));
  return stem + ".h5";
}

// A file name from a run label: "(a)" -> "_a_".
std::string file_part(std::string label) {
  for (char& ch : label)
    if (ch == '(' || ch == ')' || ch == '*') ch = '_';
  return label;
}

}  // namespace

// The one plot launcher: a script of share/hopslope (tools/plot.py, bench/plot_accuracy.py)
// writes into the temporary result folder, so the plots are part of the one published
// result. Nothing with --no-plots.
void run_plot_script(const CommonArgs& c, const std::string& script, const std::vector<std::string>& args) {
  if (!c.plots) return;
  std::vector<std::string> argv{python_interpreter(), helper_script(script)};
  argv.insert(argv.end(), args.begin(), args.end());
  run_helper(argv, c.stop, "plots");
}

int cmd_run(const RunArgs& a) {
  Scenario sc = load_scenario(a.common.scenario);
  if (!a.control.empty()) set_param(sc, "control", a.control);
  if (!a.controller.empty()) set_param(sc, "controller", a.controller);
  apply_overrides(sc, a.common.sets);
  RunPlan plan;
  const RunKey key{a.engine, sc.control.mode, sc.initial.tilt_deg, "", sc.controller};
  plan.add(key, sc, !a.common.out.empty());
  const std::unique_ptr<ResultFolder> out = prepare_output(a.common, plan);

  RunOptions opts;
  opts.record_trajectory = out != nullptr;
  opts.stop = a.common.stop;
  opts.engines = &engines_of(a.common);
  opts.controllers = &controllers_of(a.common);
  if (isatty(STDERR_FILENO) != 0) {
    opts.progress = [&](double f) { std::fprintf(stderr, "\rhopslope: %s %3.0f %%", a.engine.c_str(), 100.0 * f); };
  }
  const RunResult r = run_scenario(sc, a.engine, opts);
  if (opts.progress) std::fprintf(stderr, "\r%40s\r", "");
  throw_if_stopped(a.common.stop);
  if (r.status == RunStatus::interrupted) throw Interrupted(a.common.stop != nullptr ? a.common.stop->load() : 0);
  const json j = run_json(r);
  const bool ok = r.status == RunStatus::ok;

  if (out) {
    json stamped = j;
    stamped["provenance"] = provenance_json(a.common, "hopslope-run-1");
    out->write("run.json", dump(stamped));
    const std::string traj = write_trajectory(*out, a.common, "trajectory", r);
    plot_trajectories(*out, a.common, "run", sc, {traj});
    out->publish();
  }
  // A run that did not end healthy is reported (with its status) and exits 1; else a
  // published result whose plots failed exits 1 (kExitPlotsFailed), saying so.
  const int rc = !ok ? 1 : out && out->plots_failed() ? kExitPlotsFailed : 0;
  if (!ok) {
    std::cerr << "hopslope: the run ended " << to_string(r.status) << " at t = " << format_double(r.status_time_s)
              << " s (sample " << r.status_sample << "): " << r.status_reason << "\n";
  }
  if (a.common.json) {
    std::cout << dump(j);
    return rc;
  }
  std::cout << run_text(r, out ? a.common.out + "/{run.json," + (a.common.trajectory_format == "hdf5" ? "trajectory.h5" : "trajectory.csv") +
                                     plot_files(a.common, sc) + "}"
                               : std::string());
  return rc;
}

int cmd_paper(const PaperArgs& a) {
  const ScenarioSet set = load_scenario_set("paper", a.common.sets);
  for (const ScenarioRun& r : set.runs)
    if (r.scenario.controller != "paper")
      throw ParamError("controller", "'hopslope paper' runs the paper's compensator (its section V); got '" + r.scenario.controller +
                                         "' (compare --controllers runs another)");
  PaperRuns p;
  p.engine = a.engine;
  p.tilts_deg = a.tilts_deg;
  RunPlan plan;
  for (const ScenarioRun& r : set.runs) {
    const RunKey key{a.engine, r.scenario.control.mode, r.scenario.initial.tilt_deg, r.label};
    p.rows.push_back({r.label, r.title, r.paper_drift_m, key});
    plan.add(key, r.scenario, !a.common.out.empty());
  }
  for (const ScenarioRun& r : set.runs)
    for (double t : a.tilts_deg) {
      Scenario sc = r.scenario;
      sc.initial.tilt_deg = t;
      validate(sc);
      plan.add({a.engine, sc.control.mode, t, r.label}, sc);
    }
  const std::unique_ptr<ResultFolder> out = prepare_output(a.common, plan);
  plan.run(jobs_of(a.common), progress_wanted(a.common.json), a.common.stop, &engines_of(a.common), &controllers_of(a.common));
  throw_if_interrupted(plan, a.common);

  const json j = paper_json(p, plan);
  const std::string text = paper_text(p, plan);
  if (out) {
    json stamped = j;
    stamped["provenance"] = provenance_json(a.common, "hopslope-paper-1");
    out->write("paper.json", dump(stamped));
    out->write("paper.txt", text);
    std::vector<RunResult> rows;
    std::vector<std::string> labels;
    std::vector<std::string> csvs;
    for (const PaperRow& row : p.rows) {
      const RunResult& r = plan.result(row.key);
      rows.push_back(r);
      labels.push_back(row.label);
      csvs.push_back(write_trajectory(*out, a.common, "traj_" + a.engine + "_" + file_part(row.label), r, row.label));
    }
    out->write("summary.csv", csv_provenance(provenance_json(a.common, "hopslope-summary-1")) + summary_csv(rows, labels));
    plot_trajectories(*out, a.common, "compare", set.runs.front().scenario, csvs);
    out->publish();
  }
  if (a.common.json) std::cout << dump(j);
  else std::cout << text;
  return out && out->plots_failed() ? kExitPlotsFailed : 0;
}

// ---- hopslope compare --controllers A,B: the controller x engine x slope table (one run
// each, the scenario as given otherwise), as text, JSON (runs.json) and summary.csv. ----

namespace {

struct ControllerRow {
  std::string controller;
  std::string engine;
  double slope_deg;
  RunKey key;
  std::string label;  // "paper core 30deg"
};

std::string cell_length(const RunResult& r, double v) {
  if (r.status != RunStatus::ok) return std::string(to_string(r.status)) + " @" + format_double(r.status_time_s) + "s";
  return format_length(v);
}

}  // namespace

// The table's runs: every controller on every engine at every slope. The paper controller
// runs the scenario's control mode when --set control=... is given, else `both` (the whole
// compensator); another controller's settings are its "<controller>.<key>" rows.
int cmd_compare_controllers(const CompareArgs& a) {
  std::vector<std::string> controllers = a.controllers;
  if (!a.controller.empty()) {
    if (!controllers.empty()) throw ParamError("--controller", "give --controller NAME or --controllers A,B, not both");
    controllers.push_back(a.controller);
  }
  for (std::size_t i = 0; i < controllers.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (controllers[i] == controllers[k]) throw ParamError("--controllers", "'" + controllers[i] + "' is named twice");
  const ControllerSet& cs = controllers_of(a.common);
  const EngineSet& es = engines_of(a.common);
  for (const std::string& c : controllers) {
    if (cs.find(c) == nullptr) throw ParamError("--controllers", "unknown controller '" + c + "' (known: " + cs.names() + ")");
  }
  Scenario base = scenario_from(a.common);
  // A setting of a controller that is not in the table would be ignored.
  cs.check_settings(base, es, controllers);
  bool mode_given = false;
  for (const std::string& s : a.common.sets) mode_given = mode_given || s.rfind("control=", 0) == 0;
  if (!mode_given) base.control.mode = ControlMode::both;

  std::vector<std::string> engines = a.engines;
  if (engines.empty())
    for (const EngineInfo& e : es.engines())
      if (e.capabilities.three_d || !runs_in_3d(base)) engines.emplace_back(e.name);
  for (std::size_t i = 0; i < engines.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (engines[i] == engines[k]) throw ParamError("--engines", "'" + engines[i] + "' is named twice");
  std::vector<double> slopes = a.slopes_deg;
  if (slopes.empty()) slopes.push_back(base.ground.slope_deg);
  for (std::size_t i = 0; i < slopes.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (slopes[i] == slopes[k]) throw ParamError("--slopes", "'" + format_double(slopes[i]) + "' is named twice");

  RunPlan plan;
  std::vector<ControllerRow> rows;
  for (const std::string& c : controllers)
    for (const std::string& e : engines)
      for (const double slope : slopes) {
        Scenario s = base;
        s.controller = c;
        s.ground.slope_deg = slope;
        try {
          validate(s);
        } catch (const ParamError& err) {
          throw ParamError("--slopes", format_double(slope) + ": " + err.what());
        }
        // Each run carries its own controller's settings only (the others' were checked above).
        for (auto it = s.engine_options.begin(); it != s.engine_options.end();) {
          const std::string prefix = it->first.substr(0, it->first.find('.'));
          if (prefix != c && cs.find(prefix) != nullptr) it = s.engine_options.erase(it);
          else ++it;
        }
        const RunKey key{e, s.control.mode, s.initial.tilt_deg, "slope=" + format_double(slope), c};
        plan.add(key, s, !a.common.out.empty());
        rows.push_back({c, e, slope, key, c + " " + e + " " + format_double(slope) + "deg"});
      }
  const std::unique_ptr<ResultFolder> out = prepare_output(a.common, plan);
  plan.run(jobs_of(a.common), progress_wanted(a.common.json), a.common.stop, &es, &cs);
  throw_if_stopped(a.common.stop);
  for (const RunResult& r : plan.results())
    if (r.status == RunStatus::interrupted) throw Interrupted(a.common.stop != nullptr ? a.common.stop->load() : 0);

  std::ostringstream t;
  t << "hopslope compare: controllers";
  for (std::size_t i = 0; i < controllers.size(); ++i) t << (i ? ", " : " ") << controllers[i];
  t << " x engines x slopes; scenario " << base.name << ", alpha0 = " << format_double(base.initial.tilt_deg) << " deg, "
    << format_double(base.sim.duration_s) << " s, dt " << format_double(base.sim.dt_s) << " s; paper in mode "
    << to_string(base.control.mode) << "\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %-12s %-8s %7s %-22s %-12s %5s %-12s %s\n", "controller", "engine", "slope", "drift",
                "max |drift|", "hops", "fell", "status");
  t << line;
  json arr = json::array();
  std::vector<RunResult> results;
  std::vector<std::string> labels;
  for (const ControllerRow& row : rows) {
    const RunResult& r = plan.result(row.key);
    const double drift = runs_in_3d(r.scenario) ? r.metrics.drift_xy_m : r.metrics.drift_m;
    const std::string fell = r.metrics.fell ? "yes @" + format_double(std::round(r.metrics.fall_time_s * 1e3) / 1e3) + "s" : "no";
    std::snprintf(line, sizeof line, "  %-12s %-8s %7s %-22s %-12s %5d %-12s %s\n", row.controller.c_str(), row.engine.c_str(),
                  format_double(row.slope_deg).c_str(), cell_length(r, drift).c_str(),
                  format_length(r.metrics.max_abs_drift_m).c_str(), r.metrics.hops, fell.c_str(), to_string(r.status));
    t << line;
    json j = run_json(r);
    j["label"] = row.label;
    arr.push_back(j);
    results.push_back(r);
    labels.push_back(row.label);
  }
  const std::string text = text_of(t);
  if (out) {
    json stamped = arr;
    const json prov = provenance_json(a.common, "hopslope-runs-1");
    for (json& r : stamped) r["provenance"] = prov;
    out->write("runs.json", dump(stamped));
    out->write("summary.csv", csv_provenance(provenance_json(a.common, "hopslope-summary-1")) + summary_csv(results, labels));
    out->write("compare.txt", text);
    std::vector<std::string> csvs;
    for (const ControllerRow& row : rows) {
      csvs.push_back(write_trajectory(*out, a.common, "traj_" + row.controller + "_" + row.engine + "_s" + format_double(row.slope_deg),
                                      plan.result(row.key), row.label));
    }
    Scenario plotted = base;
    plotted.ground.slope_deg = slopes.front();
    if (slopes.size() == 1) plot_trajectories(*out, a.common, "compare", plotted, csvs);
    out->publish();
  }
  if (a.common.json) std::cout << dump(arr);
  else {
    std::cout << text;
    if (out)
      std::cout << "  wrote " << a.common.out << "/{runs.json,summary.csv,compare.txt,traj_*"
                << (a.common.trajectory_format == "hdf5" ? ".h5" : ".csv") << "}\n";
  }
  return out && out->plots_failed() ? kExitPlotsFailed : 0;
}


int cmd_compare(const CompareArgs& a) {
  if (!a.controllers.empty() || !a.controller.empty()) return cmd_compare_controllers(a);
  if (const Scenario s = scenario_from(a.common); s.controller != "paper") {
    // The engine x mode table is the paper controller's modes: another controller gets its table.
    CompareArgs with = a;
    with.controller = s.controller;
    return cmd_compare_controllers(with);
  }
  CompareRuns c;
  c.scenario = scenario_from(a.common);
  const Scenario& sc = c.scenario;
  c.engines = a.engines;
  c.tilts_deg = a.tilts_deg;
  // The default: every engine, less those without a 3-D scene when the run is in space
  // (they would refuse it).
  if (c.engines.empty())
    for (const EngineInfo& e : engines_of(a.common).engines())
      if (e.capabilities.three_d || !runs_in_3d(sc)) c.engines.emplace_back(e.name);
  for (std::size_t i = 0; i < c.engines.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (c.engines[i] == c.engines[k]) throw ParamError("--engines", "'" + c.engines[i] + "' is named twice");
  // docs/definition.md §6: rigid engines use one Coulomb coefficient, mu_static by default; report
  // runs with mu_kinetic too: the engines that declare one Coulomb mu (EngineCapabilities),
  // which offer "<engine>.use_kinetic_mu". An unknown engine fails in prepare_output().
  for (const std::string& e : c.engines) {
    const EngineInfo* info = engines_of(a.common).find(e);
    if (info != nullptr && info->capabilities.friction == FrictionModel::single_coulomb) c.mu_k_engines.push_back(e);
  }

  for (const ScenarioRun& r : load_scenario_set("paper").runs)
    for (ControlMode mode : CompareRuns::kModes)
      if (r.label == to_string(mode)) c.paper_drift_m.emplace_back(mode, r.paper_drift_m);

  RunPlan plan;
  for (const std::string& e : c.engines)
    for (ControlMode mode : CompareRuns::kModes) {
      Scenario s = sc;
      s.control.mode = mode;
      plan.add(c.mode_run(e, mode), s, !a.common.out.empty());  // trajectories only when written
    }
  for (const std::string& e : c.engines)
    for (double t : c.tilts_deg) {
      Scenario s = sc;
      s.control.mode = ControlMode::none;
      s.initial.tilt_deg = t;
      validate(s);
      plan.add(c.tilt_run(e, t), s);
    }
  for (const std::string& e : c.mu_k_engines)
    for (ControlMode mode : CompareRuns::kMuKModes) {
      Scenario s = sc;
      s.control.mode = mode;
      set_param(s, e + ".use_kinetic_mu", "1");
      plan.add(c.mu_k_run(e, mode), s);
    }
  const std::unique_ptr<ResultFolder> out = prepare_output(a.common, plan);
  plan.run(jobs_of(a.common), progress_wanted(a.common.json), a.common.stop, &engines_of(a.common), &controllers_of(a.common),
           a.common.run_hooks);
  throw_if_interrupted(plan, a.common);

  json arr = json::array();
  std::vector<RunResult> rows;
  std::vector<std::string> labels;
  for (const auto& [label, key] : c.labelled_runs()) {
    json j = run_json(plan.result(key));
    j["label"] = label;
    arr.push_back(j);
    rows.push_back(plan.result(key));
    labels.push_back(label);
  }
  const std::string text = compare_text(c, plan);

  if (out) {
    json stamped = arr;  // each run object carries the provenance of the file
    const json prov = provenance_json(a.common, "hopslope-runs-1");
    for (json& r : stamped) r["provenance"] = prov;
    out->write("runs.json", dump(stamped));
    out->write("summary.csv", csv_provenance(provenance_json(a.common, "hopslope-summary-1")) + summary_csv(rows, labels));
    std::string command = "hopslope compare";
    if (!a.engines.empty()) {
      command += " --engines ";
      for (std::size_t i = 0; i < a.engines.size(); ++i) command += (i ? "," : "") + a.engines[i];
    }
    command += " --scenario " + a.common.scenario;
    for (const std::string& s : a.common.sets) command += " --set " + s;  // each one parsed and validated
    out->write("report.md", compare_markdown(c, plan, command, text, a.common.plots ? "." + a.common.plot_format : "",
                                             a.common.trajectory_format == "hdf5" ? ".h5" : ".csv"));
    std::vector<std::string> csvs;
    for (const std::string& e : c.engines)
      for (ControlMode mode : CompareRuns::kModes) {
        csvs.push_back(write_trajectory(*out, a.common, "traj_" + e + "_" + to_string(mode), plan.result(c.mode_run(e, mode)),
                                        to_string(mode)));  // runs.json's label
      }
    plot_trajectories(*out, a.common, "compare", sc, csvs);
    out->publish();
  }
  if (a.common.json) std::cout << dump(arr);
  else {
    std::cout << text;
    if (out)
      std::cout << "\n  wrote " << a.common.out << "/{runs.json,summary.csv,report.md,traj_*"
                << (a.common.trajectory_format == "hdf5" ? ".h5" : ".csv")
                << plot_files(a.common, sc)
                << "}\n";
  }
  return out && out->plots_failed() ? kExitPlotsFailed : 0;
}

int cmd_plot(const PlotArgs& a) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(a.dir, ec)) throw ParamError("DIR", "'" + a.dir + "' is not a folder");
  const auto has = [&](const char* f) { return fs::is_regular_file(fs::path(a.dir) / f, ec); };
  if (has("sweep.json") || (!has("run.json") && !has("runs.json") && !has("paper.json") &&
                            fs::is_regular_file(fs::path(a.dir) / "results" / "sweep.json", ec))) {
    sweep::PlotArgs s;
    s.dir = a.dir;
    s.stop = a.stop;
    return sweep::cmd_sweep_plot(s);
  }
  const char* kind = has("run.json") ? "run" : has("runs.json") || has("paper.json") ? "compare" : nullptr;
  if (kind == nullptr)
    throw ParamError("DIR", "'" + a.dir + "' holds no run.json, runs.json, paper.json or sweep.json (not a hopslope result)");
  ResultFolder out(a.dir, a.stop);  // the lock, before the folder is read
  // The data: every regular file but the pictures, report.html and the note of a failed plot.
  const auto is_picture = [](const std::string& n) {
    for (const char* ext : {".png", ".svg", ".pdf"})
      if (n.size() > std::strlen(ext) && n.compare(n.size() - std::strlen(ext), std::strlen(ext), ext) == 0) return true;
    return n == "report.html" || n == "PLOTS-FAILED.txt";
  };
  std::vector<std::pair<std::string, std::string>> files;
  std::vector<std::string> csvs;
  for (const fs::directory_entry& e : fs::directory_iterator(a.dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.empty() || n[0] == '.' || !e.is_regular_file(ec) || e.is_symlink(ec) || is_picture(n)) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in.good() && !in.eof()) throw OutputError("plot: cannot read '" + e.path().string() + "'");
    files.emplace_back(n, text_of(text));
  }
  if (ec) throw ParamError("DIR", "cannot list '" + a.dir + "': " + ec.message());
  std::sort(files.begin(), files.end());
  for (const auto& [n, text] : files)
    if (n == "trajectory.csv" || n == "trajectory.h5" ||
        (n.rfind("traj_", 0) == 0 && ((n.size() > 4 && n.compare(n.size() - 4, 4, ".csv") == 0) ||
                                      (n.size() > 3 && n.compare(n.size() - 3, 3, ".h5") == 0))))
      csvs.push_back(n);
  if (csvs.empty()) throw ParamError("DIR", "'" + a.dir + "' holds no trajectory CSV or HDF5 file to plot");
  // The slope and heading the runs had (every run of a folder shares them).
  Scenario sc = load_scenario("slope30");
  for (const char* f : {"run.json", "runs.json"}) {
    for (const auto& [n, text] : files) {
      if (n != f) continue;
      try {
        json j = json::parse(text);
        if (j.is_array() && !j.empty()) j = j.front();
        if (j.contains("params")) {
          sc.ground.slope_deg = j["params"].value("slope_deg", sc.ground.slope_deg);
          sc.ground.slope_heading_deg = j["params"].value("slope_heading_deg", sc.ground.slope_heading_deg);
        }
      } catch (const json::exception& e) {
        throw ParamError(a.dir + "/" + n, std::string("damaged: ") + e.what());
      }
    }
  }
  for (const auto& [n, text] : files) out.write(n, text);
  CommonArgs c;
  c.stop = a.stop;
  c.plot_format = a.plot_format;
  plot_trajectories(out, c, kind, sc, csvs);
  out.publish();
  std::cout << "plots: " << a.dir << "/\n";
  return out.plots_failed() ? kExitPlotsFailed : 0;
}

int cmd_params(const CommonArgs& c) {
  const Scenario sc = load_scenario("slope30");
  char line[1024];
  std::snprintf(line, sizeof line, "%-22s %-8s %-14s %-40s %s\n", "key", "unit", "slope30", "range", "meaning");
  std::cout << line;
  for (const ParamInfo& p : param_table()) {
    std::snprintf(line, sizeof line, "%-22s %-8s %-14s %-40s %s\n", p.key, p.unit, get_param(sc, p.key).c_str(),
                  param_bounds_text(p).c_str(), p.doc);
    std::cout << line;
  }
  std::cout << "\nEngine settings, set as <engine>.<key>=value (--set, scenario files, sweep axes); every run "
               "writes the values it used in its 'engine_settings':\n";
  std::snprintf(line, sizeof line, "%-31s %-12s %-11s %-40s %s\n", "key", "unit", "default", "bounds", "meaning");
  std::cout << line;
  for (const EngineInfo& e : engines_of(c).engines()) {
    if (e.options.empty()) {
      std::cout << e.name << ": no settings\n";
      continue;
    }
    for (const OptionSpec& o : e.options) {
      const std::string key = std::string(e.name) + "." + o.key;
      std::snprintf(line, sizeof line, "%-31s %-12s %-11s %-40s %s\n", key.c_str(), o.unit,
                    option_default_text(o).c_str(), option_bounds_text(o).c_str(), o.note);
      std::cout << line;
    }
  }
  std::cout << "Built-in scenarios:";
  for (const std::string& s : builtin_scenarios()) std::cout << " " << s;
  std::cout << "\n";
  return 0;
}

int cmd_engines(const CommonArgs& c) {
  const EngineSet& es = engines_of(c);
  char line[512];
  for (const EngineInfo& e : es.engines()) {
    const std::string& from = es.origin(e.name);
    // The second column: whether the engine has a 3-D scene (capability three_d; "planar":
    // it runs only scenarios in the x-z plane).
    std::snprintf(line, sizeof line, "%-8s %-6s %s%s\n", e.name, e.capabilities.three_d ? "3-D" : "planar", e.description,
                  from.empty() ? "" : (" [plugin " + from + "]").c_str());
    std::cout << line;
  }
  return 0;
}

int cmd_controllers(const CommonArgs& c) {
  const ControllerSet& cs = controllers_of(c);
  char line[1024];
  for (const ControllerInfo& ci : cs.controllers()) {
    const std::string& from = cs.origin(ci.name);
    std::snprintf(line, sizeof line, "%-10s %s%s\n", ci.name, ci.description, from.empty() ? "" : (" [plugin " + from + "]").c_str());
    std::cout << line;
  }
  std::cout << "\nController settings, set as <controller>.<key>=value (--set, scenario files, sweep axes); a run "
               "writes the values it used in its 'controller_settings' (paper's settings are the control parameters "
               "of 'hopslope params'):\n";
  std::snprintf(line, sizeof line, "%-31s %-12s %-11s %-40s %s\n", "key", "unit", "default", "bounds", "meaning");
  std::cout << line;
  for (const ControllerInfo& ci : cs.controllers()) {
    if (ci.options.empty()) {
      std::cout << ci.name << ": no " << ci.name << ".<key> settings\n";
      continue;
    }
    for (const OptionSpec& o : ci.options) {
      const std::string key = std::string(ci.name) + "." + o.key;
      std::snprintf(line, sizeof line, "%-31s %-12s %-11s %-40s %s\n", key.c_str(), o.unit, option_default_text(o).c_str(),
                    option_bounds_text(o).c_str(), o.note);
      std::cout << line;
    }
  }
  return 0;
}

}  // namespace hopslope::cli
