// hopslope: run the paper's hopper on the core model and on every built engine.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "hopslope/commands.hpp"
#include "hopslope/params.hpp"

namespace {

void add_common(CLI::App* app, hopslope::cli::CommonArgs& c, bool with_scenario = true, bool with_jobs = true) {
  if (with_scenario)
    app->add_option("--scenario", c.scenario, "built-in scenario name or path to a scenario .json")
        ->capture_default_str();
  app->add_option("--set", c.sets,
                  "override a parameter, key=value (repeatable; 'hopslope params' lists every key; "
                  "engine settings are <engine>.<key>=value)");
  app->add_flag("--json", c.json, "print machine-readable JSON on stdout instead of the table");
  app->add_option("--out", c.out, "directory for JSON, CSV, Markdown and PNG output (created if missing)");
  app->add_flag("!--no-plots", c.plots, "with --out: do not run the plotting script");
  if (with_jobs)
    app->add_option("--jobs", c.jobs, "parallel runs (default: all cores); results do not depend on it")
        ->check(CLI::NonNegativeNumber);
}

}  // namespace

int main(int argc, char** argv) {
  namespace cli = hopslope::cli;
  CLI::App app{
      "hopslope: the slope-hopping spring-mass robot of Roberts et al., on the paper's own discrete-time model "
      "(engine 'core') and rebuilt in rigid-body engines, with the paper's two-step slope compensator.\n"
      "Exit status: 0 success, 2 bad input (nothing written), 1 other failure."};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hopslope 0.1.0");

  cli::RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "simulate one scenario on one engine and print its metrics");
  run_cmd->add_option("--engine", run.engine, "engine to run ('hopslope engines' lists them)")->capture_default_str();
  run_cmd->add_option("--control", run.control, "compensator mode: none | step1 | damping | both (default: the scenario's)");
  add_common(run_cmd, run.common, true, false);
  run_cmd->footer(
      "With --out DIR: DIR/run.json (the JSON of --json), DIR/trajectory.csv (every <decimation>-th sample; "
      "--set decimation=N), DIR/paths.png (x-z paths) and DIR/drift.png (drift against time).");

  cli::PaperArgs paper;
  CLI::App* paper_cmd = app.add_subcommand(
      "paper", "the paper's section V runs (a), (b), (c) and the compensator modes none/step1/both, beside the "
               "paper's 79 cm / 2.25 cm / 13 um, each with its sensitivity to alpha0");
  paper_cmd->add_option("--engine", paper.engine, "engine to run")->capture_default_str();
  paper_cmd->add_option("--tilts", paper.tilts_deg, "alpha0 values (deg) for the sensitivity sweep")
      ->delimiter(',')
      ->capture_default_str();
  add_common(paper_cmd, paper.common, false);

  cli::CompareArgs compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare",
      "every engine x {none, step1, both} on one scenario, plus each engine's no-control drift over alpha0; "
      "table, JSON, CSV, Markdown report and plots");
  compare_cmd->add_option("--engines", compare.engines, "comma-separated engines (default: every built engine)")
      ->delimiter(',');
  compare_cmd->add_option("--tilts", compare.tilts_deg, "alpha0 values (deg) for the no-control sweep")
      ->delimiter(',')
      ->capture_default_str();
  add_common(compare_cmd, compare.common);
  compare_cmd->footer(
      "With --out DIR: runs.json, summary.csv, report.md, traj_<engine>_<mode>.csv, paths.png (x-z paths per engine "
      "and mode, like the paper's Figs. 2-4) and drift.png (drift against time, all engines).");

  cli::BenchArgs bench;
  CLI::App* bench_cmd = app.add_subcommand(
      "bench", "step throughput (steps/s, real-time factor) of every engine on slope30, compensator off and on, "
               "flight only and whole run; --accuracy adds the dt sweep from 5 us to 1 ms");
  bench_cmd->add_option("--engines", bench.engines, "comma-separated engines (default: every built engine)")
      ->delimiter(',');
  bench_cmd->add_flag("--accuracy", bench.accuracy, "also sweep dt: error against the finest dt and against core");
  bench_cmd->add_option("--dts", bench.dts_s, "dt values (s) for --accuracy")->delimiter(',')->capture_default_str();
  bench_cmd->add_option("--repeat", bench.repeat, "time each case N times, keep the fastest")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_common(bench_cmd, bench.common);
  bench_cmd->footer("With --out DIR: throughput.csv, machine.csv, bench.txt and, with --accuracy, accuracy.csv and "
                    "accuracy.png (bench/plot_accuracy.py).");

  CLI::App* params_cmd = app.add_subcommand("params", "list every scenario parameter with its unit and slope30 value");
  CLI::App* engines_cmd = app.add_subcommand("engines", "list the engines built into this binary");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  try {
    if (*run_cmd) return cli::cmd_run(run);
    if (*paper_cmd) return cli::cmd_paper(paper);
    if (*compare_cmd) return cli::cmd_compare(compare);
    if (*bench_cmd) return cli::cmd_bench(bench);
    if (*params_cmd) return cli::cmd_params();
    if (*engines_cmd) return cli::cmd_engines();
  } catch (const hopslope::ParamError& e) {
    std::cerr << "hopslope: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "hopslope: error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
