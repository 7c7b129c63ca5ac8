#include "hopslope/sweep_cli.hpp"

#include "hopslope/commands.hpp"
#include "hopslope/isolation.hpp"
#include "hopslope/params.hpp"
#include "hopslope/sweep_run.hpp"

namespace hopslope::sweep {

struct SweepCli {
  CLI::App* sweep = nullptr;
  CLI::App* merge = nullptr;
  CLI::App* plot = nullptr;
  SweepArgs run;
  MergeArgs merge_args;
  PlotArgs plot_args;
  std::string case_timeout_text;
};

std::shared_ptr<SweepCli> add_sweep_command(CLI::App& app) {
  auto c = std::make_shared<SweepCli>();
  CLI::App* s = app.add_subcommand(
      "sweep",
      "run a sweep spec (sweeps/*.json): every case of a grid or sample over any parameter, engine and control "
      "mode, in parallel, sharded, resumable; then merge shards and draw the maps (docs/sweeps.md)");
  c->sweep = s;
  s->add_option("spec", c->run.spec, "the sweep spec file (JSON with // comments; sweeps/ has examples)");
  s->add_option("--engines", c->run.engines, "comma-separated engines: replaces the spec's engine axis")
      ->delimiter(',');
  s->add_option("--controller", c->run.controller,
                "the controller every case runs ('hopslope controllers'; default: the spec's, paper; a spec may "
                "instead sweep a \"controller\" axis)");
  s->add_option("--plugin", c->run.plugins,
                "load a plugin, which provides engines, controllers or both (a path, which must contain a /, or a bare name looked up only as libhopslope_<name>.so in $HOPSLOPE_PLUGIN_PATH, "
                "then <prefix>/lib/hopslope/plugins; repeatable): its engine joins the default engine axis and may be "
                "named in the spec, in --engines and in <engine>.<key> settings. An engine named with --engines that is "
                "not built in is looked up there too. --resume needs the same plugins again");
  s->add_option("--jobs", c->run.jobs, "parallel workers (default: all cores); results do not depend on it")
      ->check(hopslope::sweep::whole_number(0));
  s->add_option("--shard", c->run.shard_text,
                "K/N: run only the cases whose index is K-1 modulo N (the whole contract for clusters)");
  s->add_option("--out", c->run.out,
                "the sweep folder: sweep.json (the plan), records-K-of-N.jsonl (one fsynced line per case) and, for "
                "an unsharded sweep, results/ (results.csv, results.jsonl, report.md, maps)");
  s->add_option("--isolate", c->run.isolate_text,
                "plugins | all | none: which engines run each case in a worker process, so that a case whose engine "
                "crashes, exits or hangs is recorded as crashed / exited / timed_out and the sweep goes on (default: "
                "plugins; the built-in engines are known-safe and run in the sweep's threads)");
  s->add_option("--case-timeout", c->case_timeout_text,
                "seconds: an isolated case with no result by then is recorded timed_out and its worker killed (default: "
                "60 s + 1 ms per sample of the case; 0: no limit)");
  s->add_flag("--resume", c->run.resume, "with --out: run only the cases that have no record yet");
  s->add_flag("--dry-run", c->run.dry_run,
              "print the plan (cases, axes, engines, controllers, samples) and an estimated wall time, from the first "
              "case of each engine run once here and timed; write nothing (--json: one JSON object)");
  s->add_flag("--json", c->run.json, "print one JSON object on stdout (the results themselves without --out)");
  s->add_flag("--yes", c->run.yes, "run more than 1e6 cases, or runs of more than 1e8 samples");
  s->add_flag("!--no-plots", c->run.plots, "do not draw the maps");
  s->add_option("--x", c->run.plot_x, "the maps' x axis (an axis key of the spec)");
  s->add_option("--y", c->run.plot_y, "the maps' y axis (an axis key of the spec)");
  s->footer(
      "Exit status: 0 done (a case that diverged, failed, crashed, exited or timed out is a record, not a failure); "
      "2 bad spec or arguments, or an edited record or sweep.json (one line naming what is wrong; nothing written); 1 "
      "a failure to write (a read-only or full destination; no empty folder is left), or a map or report.html that "
      "failed (the results are published with PLOTS-FAILED.txt); 130/143 interrupted (the "
      "finished cases stay recorded: --resume goes on).\n"
      "Cluster: hopslope sweep SPEC --shard K/N --out DIR on each node (one DIR, or one per shard), then hopslope "
      "sweep merge DIR... --out OUT; tools/cluster/sweep.sbatch does it with a Slurm job array.");

  CLI::App* m = s->add_subcommand("merge", "combine sweep folders (shards) into results.csv and results.jsonl "
                                           "in plan order, with report.md and the maps; reports missing and "
                                           "duplicate cases");
  c->merge = m;
  m->add_option("dirs", c->merge_args.dirs, "sweep folders of one plan")->required();
  m->add_option("--out", c->merge_args.out, "the merged results folder (published whole)")->required();
  m->add_flag("--allow-missing", c->merge_args.allow_missing, "write the results even when cases are missing");
  m->add_flag("!--no-plots", c->merge_args.plots, "do not draw the maps");
  m->add_option("--x", c->merge_args.plot_x, "the maps' x axis");
  m->add_option("--y", c->merge_args.plot_y, "the maps' y axis");

  CLI::App* p = s->add_subcommand("plot", "draw the maps and report.md of a merged results folder again");
  c->plot = p;
  p->add_option("dir", c->plot_args.dir, "a results folder (or a sweep folder with results/)")->required();
  p->add_option("--x", c->plot_args.plot_x, "the maps' x axis");
  p->add_option("--y", c->plot_args.plot_y, "the maps' y axis");
  return c;
}

bool run_sweep_command(const SweepCli& cli, const std::atomic<int>* stop, EngineSet& engines, PluginSet& plugins,
                       int& rc, ControllerSet* controllers) {
  if (!*cli.sweep) return false;
  if (*cli.merge) {
    MergeArgs a = cli.merge_args;
    a.stop = stop;
    rc = cmd_sweep_merge(a);
  } else if (*cli.plot) {
    PlotArgs a = cli.plot_args;
    a.stop = stop;
    rc = cmd_sweep_plot(a);
  } else {
    if (cli.run.spec.empty()) throw ParamError("sweep", "needs a spec file (hopslope sweep SPEC; --help)");
    SweepArgs a = cli.run;
    a.stop = stop;
    if (!cli.case_timeout_text.empty()) a.case_timeout_s = parse_case_timeout(cli.case_timeout_text, "--case-timeout");
    cli::load_plugins(a.plugins, a.engines, plugins, engines, controllers);
    a.engine_set = &engines;
    a.controller_set = controllers;
    rc = cmd_sweep(a);
  }
  return true;
}

}  // namespace hopslope::sweep
