// hopslope export: the scene of a scenario in an engine's own format, written whole or not
// at all (write_file_atomic). The writers are the adapters' own (hopslope/scene_export.hpp):
// each builds the file with the code that builds its in-memory model.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include "hopslope/commands.hpp"
#include "hopslope/engine.hpp"
#include "hopslope/export_cli.hpp"
#include "hopslope/model.hpp"
#include "hopslope/output.hpp"
#include "hopslope/params.hpp"
#include "hopslope/scenario_io.hpp"
#include "hopslope/scene_export.hpp"

namespace hopslope::scene_export {

struct ExportCli {
  CLI::App* cmd = nullptr;
  cli::CommonArgs common;
  std::string engine;
};

std::string exporting_engines() {
  std::string list;
  for (const SceneExporter& e : scene_exporters())
    list += (list.empty() ? "" : ", ") + std::string(e.engine) + " (" + e.format + ")";
  return list;
}

std::shared_ptr<ExportCli> add_export_command(CLI::App& app) {
  auto c = std::make_shared<ExportCli>();
  const std::string can = exporting_engines().empty() ? std::string("none in this build") : exporting_engines();
  CLI::App* e = app.add_subcommand(
      "export", "write a scenario's hopper and slope as an engine's own scene file, to run in that engine's tools "
                "without hopslope (engines that can export: " + can + "; docs/export.md)");
  c->cmd = e;
  e->add_option("--engine", c->engine, "the engine whose format to write (" + can + ")")->required();
  e->add_option("--scenario", c->common.scenario, "built-in scenario name or path to a scenario .json")->capture_default_str();
  e->add_option("--set", c->common.sets,
                "override a parameter, key=value (repeatable; 'hopslope params' lists every key); engine settings "
                "<engine>.<key>=value go into the file");
  e->add_option("--out", c->common.out, "the file to write (e.g. hopper.xml), replaced whole or not at all; its folder must exist")
      ->required();
  e->footer("The file holds the scene (the bodies, the leg spring as the engine's own element, the slope, gravity, the "
            "time step, the contact settings of the adapter, the start state) and no controller: the engine runs the hopper "
            "passively, as hopslope's control mode none. A friction drawn per touchdown (mu_sigma > 0) is refused. A comment "
            "at its top gives hopslope's version and commit, the command line, every scenario parameter and every engine "
            "setting. Exit status: 0 written, 2 bad input (an unknown engine or one that cannot export, a bad --set, an "
            "--out that cannot be a file), 1 writing failed; nothing is written unless the whole file is.");
  return c;
}

namespace {

// A comment of the file cannot hold "--" (XML): written as "- -".
std::string comment_safe(std::string s) {
  for (std::size_t i = s.find("--"); i != std::string::npos; i = s.find("--", i)) s.replace(i, 2, "- -");
  return s;
}

std::string make_comment(const ExportCli& c, const Scenario& sc, const ModelPtr& model) {
  const nlohmann::json prov = cli::provenance_json(c.common, "hopslope-export-" + c.engine + "-1");
  std::string t = " Written by hopslope " + prov["hopslope_version"].get<std::string>() + " (commit " +
                  prov["commit"].get<std::string>() + ", schema " + prov["schema"].get<std::string>() + ") on " +
                  prov["date_utc"].get<std::string>() + ".\n Command (each double dash written as '- -'):";
  for (const std::string& a : c.common.argv) t += " " + a;
  t += "\n Scenario parameters:\n";
  for (const ParamInfo& info : param_table()) t += "   " + std::string(info.key) + " = " + get_param(sc, info.key) + "\n";
  for (const auto& [key, value] : sc.engine_options) t += "   " + key + " = " + format_double(value) + "\n";
  t += " Engine settings (as hopslope's adapter reports them in every run):\n";
  for (const EngineSetting& s : EngineSet::builtin().create(c.engine, model)->settings())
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

bool run_export_command(const ExportCli& c, const std::vector<std::string>& argv, int& rc) {
  if (!*c.cmd) return false;
  const SceneExporter* exporter = nullptr;
  for (const SceneExporter& e : scene_exporters())
    if (c.engine == e.engine) exporter = &e;
  if (exporter == nullptr) {
    const std::string can = exporting_engines();
    const bool known = EngineSet::builtin().find(c.engine) != nullptr;
    throw ParamError("--engine", (known ? "engine '" + c.engine + "' cannot export a scene" : "unknown engine '" + c.engine + "'") +
                                     "; engines that can export: " + (can.empty() ? "none in this build" : can));
  }
  ExportCli args = c;
  args.common.argv = argv;
  Scenario sc = load_scenario(args.common.scenario);
  apply_overrides(sc, args.common.sets);
  const ModelPtr model = make_model(sc);
  const std::string text = exporter->write(model, make_comment(args, sc, model));
  write_output(args.common.out, text);
  std::cout << "hopslope: wrote " << args.common.out << " (" << exporter->format << ", " << text.size() << " bytes)\n";
  rc = 0;
  return true;
}

}  // namespace hopslope::scene_export
