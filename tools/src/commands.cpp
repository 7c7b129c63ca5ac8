#include "hopslope/commands.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "hopslope/batch.hpp"
#include "hopslope/engine.hpp"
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

void check_out_dir(const std::string& out) {
  if (out.empty()) return;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw ParamError("--out", "'" + out + "' exists and is not a directory");
  // Fail before the runs, not after them: create the folder as a probe and remove what
  // the probe created (the files are written, atomically, only after the runs).
  if (fs::exists(out, ec)) return;
  fs::path first_missing = fs::absolute(out, ec);
  while (first_missing.has_parent_path() && !fs::exists(first_missing.parent_path(), ec))
    first_missing = first_missing.parent_path();
  if (!fs::create_directories(out, ec) || ec)
    throw ParamError("--out", "cannot create '" + out + "': " + ec.message());
  fs::remove_all(first_missing, ec);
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

}  // namespace

int cmd_run(const RunArgs& a) {
  Scenario sc = load_scenario(a.common.scenario);
  if (!a.control.empty()) set_param(sc, "control", a.control);
  apply_overrides(sc, a.common.sets);
  check_out_dir(a.common.out);
  if (find_engine(a.engine) == nullptr) create_engine(a.engine, sc);  // throws the list of engines

  RunOptions opts;
  opts.record_trajectory = !a.common.out.empty();
  if (isatty(STDERR_FILENO) != 0) {
    opts.progress = [&](double f) { std::fprintf(stderr, "\rhopslope: %s %3.0f %%", a.engine.c_str(), 100.0 * f); };
  }
  const RunResult r = run_scenario(sc, a.engine, opts);
  if (opts.progress) std::fprintf(stderr, "\r%40s\r", "");
  const json j = run_json(r);

  if (!a.common.out.empty()) {
    OutputDir out(a.common.out);
    out.add("run.json", j.dump(2) + "\n");
    out.add("trajectory.csv", trajectory_csv(r));
    out.commit();
    if (a.common.plots) make_plots("run", a.common.out, sc.ground.slope_deg, {a.common.out + "/trajectory.csv"});
  }
  if (a.common.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  const RunMetrics& m = r.metrics;
  std::cout << "hopslope run: engine " << r.engine << ", scenario " << sc.name << ", control "
            << to_string(sc.control.mode) << ", alpha0 " << format_double(sc.initial.tilt_deg) << " deg, "
            << sc.ground.slope_deg << " deg slope\n"
            << "  drift (x_b(end) - x_b(0))   " << format_length(m.drift_m) << "  (" << format_double(m.drift_m)
            << " m)\n"
            << "  centre-of-mass drift        " << format_length(m.com_drift_m) << "\n"
            << "  foot travel along slope     " << format_length(m.along_slope_m) << "\n"
            << "  max |drift| during the run  " << format_length(m.max_abs_drift_m) << "\n"
            << "  hops / touchdowns           " << m.hops << " / " << m.touchdowns << "\n"
            << "  fell                        " << (m.fell ? "yes, at " + fixed(m.fall_time_s, 4) + " s: " + m.fall_reason : "no")
            << "\n"
            << "  foot slip distance          " << format_length(m.foot_slip_m) << "\n"
            << "  peak foot penetration       " << format_length(m.peak_penetration_m) << "\n"
            << "  peak actuator force, couple " << sci(m.peak_force_n) << " N, " << sci(m.peak_couple_nm) << " N m\n"
            << "  actuator work, impulse      " << sci(m.actuator_work_j) << " J, " << sci(m.actuator_impulse_ns)
            << " N s\n"
            << "  energy initial -> final     " << fixed(m.energy_initial_j, 6) << " J -> " << fixed(m.energy_final_j, 6)
            << " J\n"
            << "  max leg tilt from normal    " << fixed(m.max_tilt_from_normal_deg, 3) << " deg\n"
            << "  steps, simulated time       " << m.steps << ", " << fixed(m.sim_time_s, 6) << " s\n"
            << "  wall time, steps/s          " << fixed(r.wall_s, 3) << " s, " << sci(r.steps_per_s) << "\n";
  if (!a.common.out.empty())
    std::cout << "  wrote                       " << a.common.out << "/{run.json,trajectory.csv,paths.png,drift.png}\n";
  return 0;
}

int cmd_paper(const PaperArgs& a) {
  check_out_dir(a.common.out);
  const ScenarioSet set = load_scenario_set("paper", a.common.sets);
  Scenario base = load_scenario("slope30");
  set_param(base, "tilt_deg", "0.006");
  apply_overrides(base, a.common.sets);
  if (find_engine(a.engine) == nullptr) create_engine(a.engine, base);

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
  const std::vector<RunResult> res = run_many(req, jobs_of(a.common), progress_wanted(a.common.json));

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
      sens.push_back({{"tilt_deg", a.tilts_deg[k]}, {"drift_m", s.metrics.drift_m}, {"fell", s.metrics.fell},
                      {"hops", s.metrics.hops}});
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
                  format_length(rows[i].paper).c_str(), format_length(m.drift_m).c_str(),
                  format_length(m.max_abs_drift_m).c_str(), m.hops, fell_text(m).c_str(),
                  (sci(m.peak_force_n) + " N").c_str(), (sci(m.peak_couple_nm) + " N m").c_str(), rows[i].title.c_str());
    t << line;
  }
  t << "\n  reductions against the same alpha0 without control (paper: step1 -97 %, both -99.9 %; (b)->(c) -99.9 %):\n";
  const RunMetrics& none = res[3].metrics;
  t << "    step1 vs none: " << pct(res[4].metrics.drift_m, none.drift_m)
    << "    both vs none: " << pct(res[5].metrics.drift_m, none.drift_m)
    << "    (c) vs (b): " << pct(res[2].metrics.drift_m, res[1].metrics.drift_m) << "\n";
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
      const RunMetrics& m = res[rows.size() + i * a.tilts_deg.size() + k].metrics;
      std::snprintf(c, sizeof c, " %11s", (format_length(m.drift_m) + (m.fell ? "F" : "")).c_str());
      t << c;
    }
    t << "\n";
  }

  if (!a.common.out.empty()) {
    OutputDir out(a.common.out);
    out.add("paper.json", j.dump(2) + "\n");
    out.add("paper.txt", t.str());
    std::vector<RunResult> first(res.begin(), res.begin() + static_cast<long>(rows.size()));
    std::vector<std::string> labels;
    std::vector<std::string> csvs;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      labels.push_back(rows[i].label);
      std::string name = rows[i].label;
      for (char& ch : name)
        if (ch == '(' || ch == ')' || ch == '*') ch = '_';
      const std::string file = "traj_" + a.engine + "_" + name + ".csv";
      out.add(file, trajectory_csv(res[i]));
      csvs.push_back(a.common.out + "/" + file);
    }
    out.add("summary.csv", summary_csv(first, labels));
    out.commit();
    if (a.common.plots) make_plots("compare", a.common.out, base.ground.slope_deg, csvs);
  }
  if (a.common.json) std::cout << j.dump(2) << "\n";
  else std::cout << t.str();
  return 0;
}

int cmd_compare(const CompareArgs& a) {
  check_out_dir(a.common.out);
  const Scenario sc = scenario_from(a.common);
  std::vector<std::string> engines = a.engines;
  if (engines.empty())
    for (const EngineInfo& e : engine_registry()) engines.emplace_back(e.name);
  // Unknown engines and engine options are rejected when an engine is created; create
  // them all now so that bad input fails before any run starts.
  for (const std::string& e : engines) create_engine(e, sc);

  const char* modes[] = {"none", "step1", "both"};
  std::vector<RunRequest> req;
  for (const std::string& e : engines)
    for (const char* mode : modes) {
      Scenario s = sc;
      set_param(s, "control", mode);
      req.push_back({std::string(mode), e, s, true});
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
  // SPEC §6: rigid engines use one Coulomb coefficient, mu_static by default; report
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
  const std::vector<RunResult> res = run_many(req, jobs_of(a.common), progress_wanted(a.common.json));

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
    const RunMetrics& none = res[i - i % 3].metrics;
    std::snprintf(line, sizeof line, "  %-8s %-6s %-10s %-9s %4d %-11s %-10s %-10s %-11s %-12s %-9s %s\n",
                  res[i].engine.c_str(), req[i].label.c_str(), format_length(m.drift_m).c_str(),
                  (i % 3 == 0 ? std::string("-") : pct(m.drift_m, none.drift_m)).c_str(), m.hops, fell_text(m).c_str(),
                  format_length(m.foot_slip_m).c_str(), format_length(m.peak_penetration_m).c_str(),
                  (sci(m.peak_force_n) + " N").c_str(), (sci(m.peak_couple_nm) + " Nm").c_str(),
                  sci(res[i].steps_per_s).c_str(), format_length(m.max_abs_drift_m).c_str());
    t << line;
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
      const RunMetrics& m = res[n_modes + e * a.tilts_deg.size() + k].metrics;
      std::string cell = format_length(m.drift_m);
      if (m.fell) cell += " F" + fixed(m.fall_time_s, 2);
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
                    req[i].label.c_str(), format_length(m.drift_m).c_str(), m.hops, fell_text(m).c_str(),
                    format_length(m.foot_slip_m).c_str());
      t << line;
    }
  }

  if (!a.common.out.empty()) {
    OutputDir out(a.common.out);
    out.add("runs.json", arr.dump(2) + "\n");
    out.add("summary.csv", summary_csv(res, labels));
    std::ostringstream md;
    md << "# hopslope compare\n\nCommand: `hopslope compare";
    if (!a.engines.empty()) {
      md << " --engines ";
      for (std::size_t i = 0; i < a.engines.size(); ++i) md << (i ? "," : "") << a.engines[i];
    }
    md << " --scenario " << a.common.scenario;
    for (const std::string& s : a.common.sets) md << " --set " << s;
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
    out.add("report.md", md.str());
    std::vector<std::string> csvs;
    for (std::size_t i = 0; i < n_modes; ++i) {
      const std::string file = "traj_" + res[i].engine + "_" + req[i].label + ".csv";
      out.add(file, trajectory_csv(res[i]));
      csvs.push_back(a.common.out + "/" + file);
    }
    out.commit();
    if (a.common.plots) make_plots("compare", a.common.out, sc.ground.slope_deg, csvs);
  }
  if (a.common.json) std::cout << arr.dump(2) << "\n";
  else {
    std::cout << t.str();
    if (!a.common.out.empty()) std::cout << "\n  wrote " << a.common.out << "/{runs.json,summary.csv,report.md,traj_*.csv,paths.png,drift.png}\n";
  }
  return 0;
}

int cmd_params() {
  const Scenario sc = load_scenario("slope30");
  std::printf("%-22s %-8s %-14s %s\n", "key", "unit", "slope30", "meaning");
  for (const ParamInfo& p : param_table())
    std::printf("%-22s %-8s %-14s %s\n", p.key, p.unit, get_param(sc, p.key).c_str(), p.doc);
  std::printf("\nEngine settings are set as <engine>.<key>=value; each engine lists its own in every run's "
              "'engine_settings' (hopslope run --engine E --json).\nBuilt-in scenarios:");
  for (const std::string& s : builtin_scenarios()) std::printf(" %s", s.c_str());
  std::printf("\n");
  return 0;
}

int cmd_engines() {
  for (const EngineInfo& e : engine_registry()) std::printf("%-8s %s\n", e.name, e.description);
  return 0;
}

}  // namespace hopslope::cli
