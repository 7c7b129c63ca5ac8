// hopslope export: the scene of a scenario in an engine's own format, written whole or not
// at all (write_file_atomic). The MJCF comes from the MuJoCo adapter's own make_mjcf()
// (engines/mujoco/mujoco_scene.hpp), the code that builds the adapter's in-memory model.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "hopslope/commands.hpp"
#include "hopslope/export_cli.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/model.hpp"
#include "hopslope/output.hpp"
#include "hopslope/params.hpp"
#include "hopslope/report.hpp"
#include "hopslope/scenario_io.hpp"

namespace hopslope {
#if HOPSLOPE_EXPORT_MUJOCO
// engines/mujoco/mujoco_engine.cpp: the standalone MJCF of the adapter's scene.
std::string mujoco_export_mjcf(ModelPtr model, const std::string& comment);
#endif
}  // namespace hopslope

namespace hopslope::scene_export {

struct ExportCli {
  CLI::App* cmd = nullptr;
  cli::CommonArgs common;
  std::string engine;
};

std::string exporting_engines() {
#if HOPSLOPE_EXPORT_MUJOCO
  return "mujoco";
#else
  return "";
#endif
}

std::shared_ptr<ExportCli> add_export_command(CLI::App& app) {
  auto c = std::make_shared<ExportCli>();
  CLI::App* e = app.add_subcommand(
      "export", "write a scenario's hopper and slope as an engine's own scene file, to run without hopslope: "
                "--engine mujoco writes MJCF (the leg spring as a MuJoCo tendon, the contact settings of the adapter, "
                "the start state as qpos0 and keyframe 'start'); docs/export.md");
  c->cmd = e;
  e->add_option("--engine", c->engine, "the engine whose format to write (engines that can export: " +
                                           (exporting_engines().empty() ? std::string("none in this build") : exporting_engines()) + ")")
      ->required();
  e->add_option("--scenario", c->common.scenario, "built-in scenario name or path to a scenario .json")->capture_default_str();
  e->add_option("--set", c->common.sets,
                "override a parameter, key=value (repeatable; 'hopslope params' lists every key); engine settings "
                "<engine>.<key>=value (e.g. mujoco.integrator=1) go into the file");
  e->add_option("--out", c->common.out, "the file to write (e.g. hopper.xml), replaced whole or not at all; its folder must exist")
      ->required();
  e->footer("The file holds the scene only: no controller (MuJoCo runs the hopper passively, as hopslope's control mode "
            "none), no per-touchdown friction draw (mu_sigma must be 0). An XML comment at its top gives hopslope's "
            "version and commit, the command line and every scenario parameter. Exit status: 0 written, 2 bad input (an "
            "unknown or non-exporting engine, a bad --set, an --out that cannot be a file), 1 writing failed; nothing is "
            "written unless the whole file is.");
  return c;
}

#if HOPSLOPE_EXPORT_MUJOCO
namespace {

// XML comments cannot hold "--": written as "- -".
std::string comment_safe(std::string s) {
  for (std::size_t i = s.find("--"); i != std::string::npos; i = s.find("--", i)) s.replace(i, 2, "- -");
  if (!s.empty() && s.back() == '-') s += ' ';
  return s;
}

std::string make_comment(const ExportCli& c, const Scenario& sc, const ModelPtr& model) {
  const nlohmann::json prov = cli::provenance_json(c.common, "hopslope-export-mjcf-1");
  std::string t = " Written by hopslope " + prov["hopslope_version"].get<std::string>() + " (commit " +
                  prov["commit"].get<std::string>() + ", schema " + prov["schema"].get<std::string>() + ") on " +
                  prov["date_utc"].get<std::string>() + ".\n Command (each double dash written as '- -'):";
  for (const std::string& a : c.common.argv) t += " " + a;
  t += "\n The scene of hopslope's MuJoCo adapter, built by the same code; the leg spring is the tendon 'leg' (in the "
       "adapter it is\n the same force applied through qfrc_applied). No controller: the hopper runs passively (hopslope "
       "mode none).\n Start: qpos0 (each joint's ref) = keyframe 'start', at rest.\n Scenario parameters:\n";
  for (const ParamInfo& info : param_table()) t += "   " + std::string(info.key) + " = " + get_param(sc, info.key) + "\n";
  for (const auto& [key, value] : sc.engine_options) t += "   " + key + " = " + format_double(value) + "\n";
  t += " Engine settings (hopslope's MuJoCo adapter):\n";
  for (const EngineSetting& s : EngineSet::builtin().create("mujoco", model)->settings())
    t += "   " + s.key + " = " + s.value + (s.note.empty() ? "" : "  (" + s.note + ")") + "\n";
  return comment_safe(t);
}

void write_output(const std::string& out, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path p(out);
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == "..") throw ParamError("--out", "'" + out + "' names a folder, not a file");
  const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
  struct stat st{};
  if (::stat(out.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw ParamError("--out", "'" + out + "' is a folder, not a file");
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw ParamError("--out", "folder '" + dir + "' cannot be opened: " + std::strerror(errno));
  try {
    write_file_atomic(fd, dir, name, text, true, "--out: ");
  } catch (const OutputError& e) {
    ::close(fd);
    throw OutputError(std::string(e.what()) + "; nothing written");
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
}

}  // namespace
#endif

bool run_export_command(const ExportCli& c, const std::vector<std::string>& argv, int& rc) {
  if (!*c.cmd) return false;
  const std::string can = exporting_engines();
  if (c.engine != "mujoco" || can.empty()) {
    const bool known = EngineSet::builtin().find(c.engine) != nullptr;
    throw ParamError("--engine", (known ? "engine '" + c.engine + "' cannot export a scene"
                                        : "unknown engine '" + c.engine + "'") +
                                     "; engines that can export: " + (can.empty() ? "none in this build" : can));
  }
#if HOPSLOPE_EXPORT_MUJOCO
  ExportCli args = c;
  args.common.argv = argv;
  Scenario sc = load_scenario(args.common.scenario);
  apply_overrides(sc, args.common.sets);
  const ModelPtr model = make_model(sc);
  const std::string text = mujoco_export_mjcf(model, make_comment(args, sc, model));
  write_output(args.common.out, text);
  std::cout << "hopslope: wrote " << args.common.out << " (MJCF, " << text.size() << " bytes)\n";
#else
  (void)argv;
#endif
  rc = 0;
  return true;
}

}  // namespace hopslope::scene_export
