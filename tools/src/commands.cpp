#include "hopslope/commands.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "hopslope/batch.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/output.hpp"
#include "hopslope/report.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope::cli {

using nlohmann::json;

namespace {

Scenario scenario_from(const CommonArgs& c) {
  Scenario sc = load_scenario(c.scenario);
  apply_overrides(sc, c.sets);
  return sc;
}

// The result folder of --out, opened before any run: its lock is taken and its
// temporary folder created, so that a folder that cannot be written, or one another
// hopslope is writing, fails before the runs instead of after them.
std::unique_ptr<ResultFolder> open_out(const CommonArgs& c) {
  return c.out.empty() ? nullptr : std::make_unique<ResultFolder>(c.out, c.stop);
}

// A trajectory row is ~100 bytes in memory and ~200 in its CSV: 2e7 rows is ~2 GB/4 GB.
constexpr double kMaxTrajectoryRows = 2e7;

// Refuses runs too long to start without confirmation and trajectories too large to
// keep in memory.
void check_run_size(const Scenario& sc, const CommonArgs& c, bool records_trajectory) {
  const double samples = sc.sim.duration_s / sc.sim.dt_s;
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

std::string dump(const json& j) { return j.dump(2, ' ', false, json::error_handler_t::replace) + "\n"; }

// Interrupted runs stop the whole command: nothing is published.
void throw_if_interrupted(const std::vector<RunResult>& res, const CommonArgs& c) {
  throw_if_stopped(c.stop);
  for (const RunResult& r : res)
    if (r.status == RunStatus::interrupted) throw Interrupted(c.stop != nullptr ? c.stop->load() : 0);
}

// The plots, written by tools/plot.py into the temporary folder, so they are part of the
// one published result.
void make_plots(ResultFolder& out, const CommonArgs& c, const char* kind, double slope_deg,
                const std::vector<std::string>& csv_files) {
  if (!c.plots) return;
  std::vector<std::string> argv{python_interpreter(), helper_script("plot.py"), kind, "--out", out.staging_path(),
                                "--slope-deg", format_double(slope_deg)};
  for (const std::string& f : csv_files) argv.push_back(out.staging_path() + "/" + f);
  run_helper(argv, c.stop, "plots");
}

int jobs_of(const CommonArgs& c) { return c.jobs > 0 ? c.jobs : default_jobs(); }

bool progress_wanted(bool json_mode) { return !json_mode || isatty(STDERR_FILENO) != 0; }

std::string pct(double reduced, double base) {
  if (!(std::abs(base) > 0.0) || !std::isfinite(reduced)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.2f %%", 100.0 * (std::abs(reduced) - std::abs(base)) / std::abs(base));
  return buf;
}

std::string fixed(double v, int prec) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", prec, v);
  return buf;
}

std::string sci(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string fell_text(const RunMetrics& m) { return m.fell ? "yes @" + fixed(m.fall_time_s, 3) + "s" : "no"; }

// A run that did not end healthy: "diverged @1.234s" (the drift columns show this instead
// of a number).
std::string status_cell(const RunResult& r) { return std::string(to_string(r.status)) + " @" + fixed(r.status_time_s, 3) + "s"; }
std::string drift_cell(const RunResult& r) {
  return r.status == RunStatus::ok ? format_length(r.metrics.drift_m) : status_cell(r);
}
std::string pct_cell(const RunResult& r, const RunResult& base) {
  if (r.status != RunStatus::ok || base.status != RunStatus::ok) return "n/a";
  return pct(r.metrics.drift_m, base.metrics.drift_m);
}

}  // namespace

int cmd_run(const RunArgs& a) {
  Scenario sc = load_scenario(a.common.scenario);
  if (!a.control.empty()) set_param(sc, "control", a.control);
  apply_overrides(sc, a.common.sets);
  if (find_engine(a.engine) == nullptr) create_engine(a.engine, sc);  // throws the list of engines
  check_engine_settings_in_run(sc, {a.engine});
  check_run_size(sc, a.common, !a.common.out.empty());
  const std::unique_ptr<ResultFolder> out = open_out(a.common);

  RunOptions opts;
  opts.record_trajectory = out != nullptr;
  opts.stop = a.common.stop;
  if (isatty(STDERR_FILENO) != 0) {
    opts.progress = [&](double f) { std::fprintf(stderr, "\rhopslope: %s %3.0f %%", a.engine.c_str(), 100.0 * f); };
  }
  const RunResult r = run_scenario(sc, a.engine, opts);
  if (opts.progress) std::fprintf(stderr, "\r%40s\r", "");
  throw_if_interrupted({}, a.common);
  if (r.status == RunStatus::interrupted) throw Interrupted(a.common.stop != nullptr ? a.common.stop->load() : 0);
  const json j = run_json(r);
  const bool ok = r.status == RunStatus::ok;

  if (out) {
    out->write("run.json", dump(j));
    out->write("trajectory.csv", trajectory_csv(r));
    make_plots(*out, a.common, "run", sc.ground.slope_deg, {"trajectory.csv"});
    out->publish();
  }
  // A run that did not end healthy is reported (with its status) and exits 1.
  const int rc = ok ? 0 : 1;
  if (!ok) {
    std::cerr << "hopslope: the run ended " << to_string(r.status) << " at t = " << format_double(r.status_time_s)
              << " s (sample " << r.status_sample << "): " << r.status_reason << "\n";
  }
  if (a.common.json) {
    std::cout << dump(j);
    return rc;
  }
  const RunMetrics& m = r.metrics;
  std::cout << "hopslope run: engine " << r.engine << ", scenario " << sc.name << ", control "
            << to_string(sc.control.mode) << ", alpha0 " << format_double(sc.initial.tilt_deg) << " deg, "
            << sc.ground.slope_deg << " deg slope\n";
  if (!ok) {
    std::cout << "  status                      " << to_string(r.status) << " at t = " << fixed(r.status_time_s, 6)
              << " s, sample " << r.status_sample << ": " << r.status_reason << "\n"
              << "  (no drift is reported for this run; the numbers below stop at the last healthy sample)\n";
  }
  std::cout << "  drift (x_b(end) - x_b(0))   " << (ok ? format_length(m.drift_m) : drift_cell(r)) << "  ("
            << (ok ? format_double(m.drift_m) : std::string("-")) << " m)\n"
            << "  centre-of-mass drift        " << (ok ? format_length(m.com_drift_m) : std::string("-")) << "\n"
            << "  foot travel along slope     " << format_length(m.foot_travel_m) << "  (first to last contact)\n"
            << "  max |drift| during the run  " << format_length(m.max_abs_drift_m) << "\n"
            << "  hops / stances / bounces    " << m.hops << " / " << m.stances << " / " << m.bounces
            << "  (longest bounce " << sci(m.longest_bounce_s) << " s; bounce limit " << sci(m.bounce_limit_s)
            << " s)\n"
            << "  fell                        " << (m.fell ? "yes, at " + fixed(m.fall_time_s, 4) + " s: " + m.fall_reason : "no")
            << "\n"
            << "  foot slip path, net         " << format_length(m.foot_slip_path_m) << ", "
            << format_length(m.foot_slip_net_m) << "\n"
            << "  peak foot penetration       " << format_length(m.peak_penetration_m) << "\n"
            << "  peak actuator force, couple " << sci(m.peak_force_N) << " N, " << sci(m.peak_couple_N_m) << " N m\n"
            << "  actuator work, impulse      " << sci(m.actuator_work_J) << " J, " << sci(m.actuator_impulse_N_s)
            << " N s\n"
            << "  energy initial -> final     " << fixed(m.energy_initial_J, 6) << " J -> " << fixed(m.energy_final_J, 6)
            << " J\n"
            << "  max leg tilt from normal    " << fixed(m.max_tilt_from_normal_deg, 3) << " deg\n"
            << "  steps, simulated time       " << m.steps << ", " << fixed(m.sim_time_s, 6) << " s\n"
            << "  wall time, steps/s          " << fixed(r.wall_s, 3) << " s, " << sci(r.steps_per_s) << "\n";
  if (sc.control.mode != ControlMode::none) {
    const CompensatorTelemetry& c = r.control;
    std::cout << "  compensator                 " << c.flights << " flights planned, " << c.bounces
              << " bounces ignored; stance commands " << c.stance_ticks << " ticks, cone-scaled " << c.cone_scaled_ticks
              << ", zeroed " << c.cone_zeroed_ticks << "; force-limited " << c.force_limited_ticks << " ticks\n";
    const std::string blocked = compensator_blocked_reason(c, sc.control, sc.ground.slope_deg);
    if (!blocked.empty()) std::cout << "  compensator could not act:  " << blocked << "\n";
  }
  if (out)
    std::cout << "  wrote                       " << a.common.out << "/{run.json,trajectory.csv"
              << (a.common.plots ? ",paths.png,drift.png" : "") << "}\n";
  return rc;
}

int cmd_paper(const PaperArgs& a) {
  const ScenarioSet set = load_scenario_set("paper", a.common.sets);
  Scenario base = load_scenario("slope30");
  set_param(base, "tilt_deg", "0.006");
  apply_overrides(base, a.common.sets);
  if (find_engine(a.engine) == nullptr) create_engine(a.engine, base);
  check_engine_settings_in_run(base, {a.engine});
  check_run_size(base, a.common, !a.common.out.empty());
  for (const ScenarioRun& r : set.runs) check_run_size(r.scenario, a.common, !a.common.out.empty());
  const std::unique_ptr<ResultFolder> out = open_out(a.common);

  struct Row {
    std::string label, title;
    double paper;
    Scenario sc;
  };
  std::vector<Row> rows;
  for (const ScenarioRun& r : set.runs) rows.push_back({"(" + r.label + ")", r.title, r.paper_drift_m, r.scenario});
  const double paper_for_mode[] = {0.79, 0.0225, 13e-6};
  const char* modes[] = {"none", "step1", "both"};
  for (int i = 0; i < 3; ++i) {
    Scenario sc = base;
    set_param(sc, "control", modes[i]);
    sc.name = "slope30/" + std::string(modes[i]);
    rows.push_back({modes[i], std::string("slope30, alpha0 = ") + format_double(sc.initial.tilt_deg) + " deg, control " + modes[i],
                    paper_for_mode[i], sc});
  }
  {
    // Eq. (11) without its flight term: the touchdown angle that cancels the impact's
    // spin alone (docs/model.md, "eq. (11)"). Not in the paper; shows what the term costs.
    Scenario sc = base;
    set_param(sc, "control", "both");
    set_param(sc, "eq11_flight_weight", "0");
    sc.name = "slope30/both-w0";
    rows.push_back({"both*", "as 'both' with eq11_flight_weight = 0 (eq. 11 without its 1/T term; not in the paper)",
                    13e-6, sc});
  }
  std::vector<RunRequest> req;
  for (const Row& r : rows) req.push_back({r.label, a.engine, r.sc, !a.common.out.empty()});
  for (const Row& r : rows)
    for (double t : a.tilts_deg) {
      Scenario sc = r.sc;
      sc.initial.tilt_deg = t;
      validate(sc);
      req.push_back({r.label + " a0=" + format_double(t), a.engine, sc, false});
    }
  const std::vector<RunResult> res = run_many(req, jobs_of(a.common), progress_wanted(a.common.json), a.common.stop);
  throw_if_interrupted(res, a.common);

  json j;
  j["engine"] = a.engine;
  j["tilts_deg"] = a.tilts_deg;
  j["runs"] = json::array();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    json rj = run_json(res[i]);
    rj["label"] = rows[i].label;
    rj["title"] = rows[i].title;
    rj["paper_drift_m"] = rows[i].paper;
    json sens = json::array();
    for (std::size_t k = 0; k < a.tilts_deg.size(); ++k) {
      const RunResult& s = res[rows.size() + i * a.tilts_deg.size() + k];
      const bool ok = s.status == RunStatus::ok;
      sens.push_back({{"tilt_deg", a.tilts_deg[k]}, {"drift_m", ok ? json(s.metrics.drift_m) : json(nullptr)},
                      {"fell", s.metrics.fell}, {"hops", s.metrics.hops}, {"status", to_string(s.status)}});
    }
    rj["sensitivity"] = sens;
    j["runs"].push_back(rj);
  }

  std::ostringstream t;
  t << "hopslope paper: the paper's section V on engine '" << a.engine << "' (3 s, 200 kHz unless overridden)\n\n";
  t << "  run     paper drift   hopslope drift   max|drift|   hops  fell         peak F     peak couple  what\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RunMetrics& m = res[i].metrics;
    char line[512];
    std::snprintf(line, sizeof line, "  %-6s  %-12s  %-15s  %-11s  %4d  %-11s  %-9s  %-11s  %s\n", rows[i].label.c_str(),
                  format_length(rows[i].paper).c_str(), drift_cell(res[i]).c_str(),
                  res[i].status == RunStatus::ok ? format_length(m.max_abs_drift_m).c_str() : "-", m.hops, fell_text(m).c_str(),
                  (sci(m.peak_force_N) + " N").c_str(), (sci(m.peak_couple_N_m) + " N m").c_str(), rows[i].title.c_str());
    t << line;
  }
  t << "\n  reductions against the same alpha0 without control (paper: step1 -97 %, both -99.9 %; (b)->(c) -99.9 %):\n";
  t << "    step1 vs none: " << pct_cell(res[4], res[3]) << "    both vs none: " << pct_cell(res[5], res[3])
    << "    (c) vs (b): " << pct_cell(res[2], res[1]) << "\n";
  t << "\n  sensitivity: drift after 3 s against the initial tilt alpha0 (deg); F = fell\n  run   ";
  for (double tl : a.tilts_deg) {
    char c[32];
    std::snprintf(c, sizeof c, " %11s", format_double(tl).c_str());
    t << c;
  }
  t << "\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    char c[32];
    std::snprintf(c, sizeof c, "  %-6s", rows[i].label.c_str());
    t << c;
    for (std::size_t k = 0; k < a.tilts_deg.size(); ++k) {
      const RunResult& rk = res[rows.size() + i * a.tilts_deg.size() + k];
      const std::string cell = rk.status == RunStatus::ok ? format_length(rk.metrics.drift_m) + (rk.metrics.fell ? "F" : "")
                                                          : std::string(to_string(rk.status));
      std::snprintf(c, sizeof c, " %11s", cell.c_str());
      t << c;
    }
    t << "\n";
  }

  if (out) {
    out->write("paper.json", dump(j));
    out->write("paper.txt", t.str());
    std::vector<RunResult> first(res.begin(), res.begin() + static_cast<long>(rows.size()));
    std::vector<std::string> labels;
    std::vector<std::string> csvs;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      labels.push_back(rows[i].label);
      std::string name = rows[i].label;
      for (char& ch : name)
        if (ch == '(' || ch == ')' || ch == '*') ch = '_';
      const std::string file = "traj_" + a.engine + "_" + name + ".csv";
      out->write(file, trajectory_csv(res[i]));
      csvs.push_back(file);
    }
    out->write("summary.csv", summary_csv(first, labels));
    make_plots(*out, a.common, "compare", base.ground.slope_deg, csvs);
    out->publish();
  }
  if (a.common.json) std::cout << dump(j);
  else std::cout << t.str();
  return 0;
}

int cmd_compare(const CompareArgs& a) {
  const Scenario sc = scenario_from(a.common);
  std::vector<std::string> engines = a.engines;
  if (engines.empty())
    for (const EngineInfo& e : engine_registry()) engines.emplace_back(e.name);
  for (std::size_t i = 0; i < engines.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (engines[i] == engines[k]) throw ParamError("--engines", "'" + engines[i] + "' is named twice");
  // Unknown engines and engine options are rejected when an engine is created; create
  // them all now so that bad input fails before any run starts.
  for (const std::string& e : engines) create_engine(e, sc);
  check_engine_settings_in_run(sc, engines);
  check_run_size(sc, a.common, !a.common.out.empty());
  const std::unique_ptr<ResultFolder> out = open_out(a.common);

  const char* modes[] = {"none", "step1", "both"};
  std::vector<RunRequest> req;
  for (const std::string& e : engines)
    for (const char* mode : modes) {
      Scenario s = sc;
      set_param(s, "control", mode);
      req.push_back({std::string(mode), e, s, out != nullptr});  // trajectories only when written
    }
  const std::size_t n_modes = req.size();
  for (const std::string& e : engines)
    for (double t : a.tilts_deg) {
      Scenario s = sc;
      set_param(s, "control", "none");
      s.initial.tilt_deg = t;
      validate(s);
      req.push_back({"none a0=" + format_double(t), e, s, false});
    }
  // docs/definition.md §6: rigid engines use one Coulomb coefficient, mu_static by default; report
  // runs with mu_kinetic too (engines that offer "<engine>.use_kinetic_mu").
  const std::size_t n_before_muk = req.size();
  for (const std::string& e : engines)
    for (const char* mode : {"none", "both"}) {
      Scenario s = sc;
      set_param(s, "control", mode);
      set_param(s, e + ".use_kinetic_mu", "1");
      try {
        create_engine(e, s);
      } catch (const ParamError&) {
        continue;  // this engine has no such option (core uses both coefficients)
      }
      req.push_back({std::string(mode) + " mu_k", e, s, false});
    }
  const std::vector<RunResult> res = run_many(req, jobs_of(a.common), progress_wanted(a.common.json), a.common.stop);
  throw_if_interrupted(res, a.common);

  json arr = json::array();
  std::vector<std::string> labels;
  for (std::size_t i = 0; i < res.size(); ++i) {
    json j = run_json(res[i]);
    j["label"] = req[i].label;
    arr.push_back(j);
    labels.push_back(req[i].label);
  }

  std::ostringstream t;
  t << "hopslope compare: scenario " << sc.name << ", alpha0 = " << format_double(sc.initial.tilt_deg) << " deg, "
    << format_double(sc.sim.duration_s) << " s at " << sci(1.0 / sc.sim.dt_s) << " Hz\n"
    << "  the paper (one MATLAB run, idealised contact): none ~79 cm, step 1 ~2.25 cm (-97 %), both ~13 um "
       "(-99.9 %); 'hopslope paper' runs its own section V cases\n\n";
  char line[512];
  std::snprintf(line, sizeof line, "  %-8s %-6s %-10s %-9s %4s %-11s %-10s %-10s %-11s %-12s %-9s %s\n", "engine", "mode",
                "drift", "vs none", "hops", "fell", "foot slip", "peak pen", "peak F", "peak couple", "steps/s",
                "max|drift|");
  t << line;
  for (std::size_t i = 0; i < n_modes; ++i) {
    const RunMetrics& m = res[i].metrics;
    std::snprintf(line, sizeof line, "  %-8s %-6s %-10s %-9s %4d %-11s %-10s %-10s %-11s %-12s %-9s %s\n",
                  res[i].engine.c_str(), req[i].label.c_str(), drift_cell(res[i]).c_str(),
                  (i % 3 == 0 ? std::string("-") : pct_cell(res[i], res[i - i % 3])).c_str(), m.hops, fell_text(m).c_str(),
                  format_length(m.foot_slip_path_m).c_str(), format_length(m.peak_penetration_m).c_str(),
                  (sci(m.peak_force_N) + " N").c_str(), (sci(m.peak_couple_N_m) + " Nm").c_str(),
                  sci(res[i].steps_per_s).c_str(),
                  res[i].status == RunStatus::ok ? format_length(m.max_abs_drift_m).c_str() : "-");
    t << line;
  }
  for (std::size_t i = 0; i < n_modes; ++i) {
    const std::string blocked =
        compensator_blocked_reason(res[i].control, res[i].scenario.control, res[i].scenario.ground.slope_deg);
    if (!blocked.empty()) t << "  note: " << res[i].engine << " " << req[i].label << ": " << blocked << "\n";
  }
  t << "\n  no-control drift against alpha0 (deg); F = fell (time)\n  engine  ";
  for (double tl : a.tilts_deg) {
    std::snprintf(line, sizeof line, " %16s", format_double(tl).c_str());
    t << line;
  }
  t << "\n";
  for (std::size_t e = 0; e < engines.size(); ++e) {
    std::snprintf(line, sizeof line, "  %-8s", engines[e].c_str());
    t << line;
    for (std::size_t k = 0; k < a.tilts_deg.size(); ++k) {
      const RunResult& rk = res[n_modes + e * a.tilts_deg.size() + k];
      const RunMetrics& m = rk.metrics;
      std::string cell = drift_cell(rk);
      if (m.fell && rk.status == RunStatus::ok) cell += " F" + fixed(m.fall_time_s, 2);
      std::snprintf(line, sizeof line, " %16s", cell.c_str());
      t << line;
    }
    t << "\n";
  }

  if (res.size() > n_before_muk) {
    t << "\n  rigid engines with their one Coulomb mu = mu_kinetic (" << format_double(sc.ground.mu_kinetic)
      << " < tan phi) instead of mu_static (<engine>.use_kinetic_mu=1)\n";
    for (std::size_t i = n_before_muk; i < res.size(); ++i) {
      const RunMetrics& m = res[i].metrics;
      std::snprintf(line, sizeof line, "  %-8s %-8s drift %-10s hops %d, fell %s, foot slip %s\n", res[i].engine.c_str(),
                    req[i].label.c_str(), drift_cell(res[i]).c_str(), m.hops, fell_text(m).c_str(),
                    format_length(m.foot_slip_path_m).c_str());
      t << line;
    }
  }

  bool all_ok = true;
  for (const RunResult& r : res) all_ok = all_ok && r.status == RunStatus::ok;
  if (!all_ok) {
    t << "\n  runs that did not end healthy (no drift is reported for them; see docs/results.md, \"Numerical health\")\n";
    for (std::size_t i = 0; i < res.size(); ++i) {
      if (res[i].status == RunStatus::ok) continue;
      t << "  " << res[i].engine << " " << req[i].label << ": " << to_string(res[i].status) << " at t = "
        << format_double(res[i].status_time_s) << " s (sample " << res[i].status_sample << "): " << res[i].status_reason
        << "\n";
    }
  }

  if (out) {
    out->write("runs.json", dump(arr));
    out->write("summary.csv", summary_csv(res, labels));
    std::ostringstream md;
    md << "# hopslope compare\n\nCommand: `hopslope compare";
    if (!a.engines.empty()) {
      md << " --engines ";
      for (std::size_t i = 0; i < a.engines.size(); ++i) md << (i ? "," : "") << a.engines[i];
    }
    md << " --scenario " << a.common.scenario;
    for (const std::string& s : a.common.sets) md << " --set " << s;  // each one parsed and validated
    md << "`\n\n```\n" << t.str() << "```\n\n";
    md << "![x-z paths](paths.png)\n\n![drift against time](drift.png)\n\n## Engine settings\n\n";
    for (std::size_t e = 0; e < engines.size(); ++e) {
      md << "### " << engines[e] << "\n\n| setting | value | note |\n|---|---|---|\n";
      for (const EngineSetting& s : res[e * 3].settings) md << "| `" << s.key << "` | " << s.value << " | " << s.note << " |\n";
      md << "\n";
    }
    md << "## Parameters\n\n| key | value |\n|---|---|\n";
    const json params = params_json(sc);
    for (const auto& [k, v] : params.items()) md << "| `" << k << "` | " << v.dump() << " |\n";
    md << "\nEvery number above comes from the runs in `runs.json` (one object per run, the keys of "
          "`hopslope run --json`). Trajectories are in `traj_<engine>_<mode>.csv`.\n";
    out->write("report.md", md.str());
    std::vector<std::string> csvs;
    for (std::size_t i = 0; i < n_modes; ++i) {
      const std::string file = "traj_" + res[i].engine + "_" + req[i].label + ".csv";
      out->write(file, trajectory_csv(res[i]));
      csvs.push_back(file);
    }
    make_plots(*out, a.common, "compare", sc.ground.slope_deg, csvs);
    out->publish();
  }
  if (a.common.json) std::cout << dump(arr);
  else {
    std::cout << t.str();
    if (out)
      std::cout << "\n  wrote " << a.common.out << "/{runs.json,summary.csv,report.md,traj_*.csv"
                << (a.common.plots ? ",paths.png,drift.png" : "") << "}\n";
  }
  return 0;
}

int cmd_params() {
  const Scenario sc = load_scenario("slope30");
  char line[512];
  std::snprintf(line, sizeof line, "%-22s %-8s %-14s %s\n", "key", "unit", "slope30", "meaning");
  std::cout << line;
  for (const ParamInfo& p : param_table()) {
    std::snprintf(line, sizeof line, "%-22s %-8s %-14s %s\n", p.key, p.unit, get_param(sc, p.key).c_str(), p.doc);
    std::cout << line;
  }
  std::cout << "\nEngine settings are set as <engine>.<key>=value; each engine lists its own in every run's "
               "'engine_settings' (hopslope run --engine E --json).\nBuilt-in scenarios:";
  for (const std::string& s : builtin_scenarios()) std::cout << " " << s;
  std::cout << "\n";
  return 0;
}

int cmd_engines() {
  char line[512];
  for (const EngineInfo& e : engine_registry()) {
    std::snprintf(line, sizeof line, "%-8s %s\n", e.name, e.description);
    std::cout << line;
  }
  return 0;
}

}  // namespace hopslope::cli
