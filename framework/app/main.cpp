// aom: automatic object modelling. See `aom --help` and README.md.
#include <iostream>

#include <CLI/CLI.hpp>

#include <aom/version.hpp>

#include "commands.hpp"
#include "report_command.hpp"
#ifdef AOM_HAVE_CALIBRATION
#include "calibrate_command.hpp"
#endif
#include "import_command.hpp"
#include "run_evaluation.hpp"
#include "segment_command.hpp"
#include "sweep_command.hpp"

namespace {

void addConfigOptions(CLI::App& command, aom::app::ConfigOptions& options, bool config_required) {
  auto* config = command.add_option("config", options.config, "config file (YAML)");
  if (config_required) config->required();
  command.add_option("--set", options.overrides, "override a value: INSTANCE.KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  command.add_option("--plugin-path", options.plugin_paths, "also search this folder for plugins (repeatable)")
      ->allow_extra_args(false);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aom: builds complete 3-D models of rigid objects with a camera and a robot arm"};
  app.require_subcommand(0, 1);
  bool show_version = false;
  app.add_flag("--version", show_version, "print the version and the plugin SDK ABI");

  aom::app::ConfigOptions run_options;
  std::string out;
  std::uint64_t seed = 0;
  auto* run = app.add_subcommand("run", "run a modelling job (no CONFIG: the embedded configs/default.yaml)");
  addConfigOptions(*run, run_options, false);
  run->add_option("--out", out, "run folder (default: RUN_ROOT/NAME-TIMESTAMP)");
  auto* seed_option = run->add_option("--seed", seed, "random seed (overrides the config's seed)");
  bool dry_run = false;
  run->add_flag("--dry-run", dry_run,
                "construct and configure every instance and write the run folder, then stop before modelling");
  std::string resume;
  run->add_option("--resume", resume, "continue the run in RUN_DIR from its last checkpoint (after a kill or crash)")
      ->type_name("RUN_DIR");
  bool record = false;
  run->add_flag("--record", record,
                "keep every frame and arm action in the run folder, as the config key record: true does (TUM RGB-D layout: rgb/, depth/, rgb.txt, "
                "depth.txt, associations.txt, camera.yaml, actions.jsonl; in simulation groundtruth.txt and the mesh)");
  int halt_after_steps = 0;
  run->add_option("--halt-after-steps", halt_after_steps, "test hook: exit with code 75 after the N-th checkpoint")
      ->group("")  // hidden from --help
      ->check(CLI::NonNegativeNumber);

  aom::app::ConfigOptions validate_options;
  auto* validate = app.add_subcommand("validate", "check a config without constructing anything");
  addConfigOptions(*validate, validate_options, true);

  aom::app::ConfigOptions preview_options;
  std::string preview_out;
  int preview_pushes = 0;
  auto* preview = app.add_subcommand("sim-preview", "settle the simulated world and write what the camera sees");
  addConfigOptions(*preview, preview_options, true);
  preview->add_option("--out", preview_out, "folder for rgb.png, depth.png, cloud.ply")->required();
  preview->add_option("--pushes", preview_pushes, "also after each of N pushes")->check(CLI::Range(0, 1000));

  std::string eval_folder;
  auto* eval = app.add_subcommand("eval", "evaluate a simulated run folder against the world's ground truth");
  eval->add_option("RUN_DIR", eval_folder, "the run folder (holds config.yaml, model.ply, poses.csv, truth_poses.csv)")
      ->required();

  std::string plugin_name;
  std::vector<std::string> plugin_paths;
  auto* plugins = app.add_subcommand("plugins", "list plugins, or print one plugin's parameter table");
  plugins->add_option("name", plugin_name, "plugin whose parameters to print");
  plugins->add_option("--plugin-path", plugin_paths, "also search this folder (repeatable)")->allow_extra_args(false);

  const aom::app::SweepCommand sweep(app);
  const aom::app::ReportCommands reports(app);
  const aom::app::ImportCommand import(app);
  const aom::app::SegmentCommand segment(app);

#ifdef AOM_HAVE_CALIBRATION
  aom::app::CalibrateOptions calibrate_options;
  auto* calibrate = app.add_subcommand(
      "calibrate", "the camera's pose in the table frame from a ChArUco board on the table (configs/boards/charuco_board.yaml) "
                   "or from landmark sheets of known size at known places (--sheets configs/boards/landmark_sheets.yaml)");
  calibrate->add_option("config", calibrate_options.config.config, "config file (YAML) with the camera slot");
  calibrate->add_option("--set", calibrate_options.config.overrides, "override a value: INSTANCE.KEY=VALUE (repeatable)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
  calibrate->add_option("--plugin-path", calibrate_options.config.plugin_paths, "also search this folder (repeatable)")
      ->allow_extra_args(false);
  auto* board_option =
      calibrate->add_option("--board", calibrate_options.board, "board file (default: the built-in configs/boards/charuco_board.yaml)");
  calibrate
      ->add_option("--sheets", calibrate_options.sheets,
                   "calibrate from plain sheets of paper lying at known places instead of the board: their layout file "
                   "(configs/boards/landmark_sheets.yaml)")
      ->excludes(board_option);
  calibrate->add_option("--out", calibrate_options.out,
                        "camera file to write (default: the camera's pose_file, which the camera plugins read)");
  calibrate->add_option("--frames", calibrate_options.frames, "captures fitted together")->check(CLI::Range(1, 1000));
  calibrate->add_option("--board-image", calibrate_options.board_image, "write a printable PNG of the board and stop");
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? aom::app::kExitOk : aom::app::kExitInvalid;
  }

  if (show_version) {
    std::cout << "aom " << AOM_VERSION_STRING << " (plugin SDK ABI " << AOM_SDK_ABI_VERSION << ")\n";
    return aom::app::kExitOk;
  }
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    if (*run) {
      if (*seed_option) run_options.seed = seed;
      aom::app::RunRequest request;
      request.options = run_options;
      if (!out.empty()) request.out = out;
      request.command_line = command_line;
      request.dry_run = dry_run;
      if (!resume.empty()) request.resume = resume;
      request.halt_after_steps = halt_after_steps;
      request.record = record;
      return aom::app::runCommand(request);
    }
    if (*validate) return aom::app::validateCommand(validate_options);
    if (*eval) return aom::app::evalCommand(eval_folder);
    if (*preview) return aom::app::simPreviewCommand(preview_options, preview_out, preview_pushes);
    if (*plugins) return aom::app::pluginsCommand(plugin_name, plugin_paths);
    if (sweep.selected()) return sweep.run();
    if (reports.selected()) return reports.run();
    if (import.selected()) return import.run();
    if (segment.selected()) return segment.run();
#ifdef AOM_HAVE_CALIBRATION
    if (*calibrate) {
      if (calibrate_options.config.config.empty() && calibrate_options.board_image.empty()) {
        std::cerr << "aom calibrate: give CONFIG (a config with the camera slot), or --board-image FILE\n";
        return aom::app::kExitInvalid;
      }
      return aom::app::calibrateCommand(calibrate_options);
    }
#endif
  } catch (const std::exception& e) {
    std::cerr << "aom: " << e.what() << "\n";
    return aom::app::kExitFailure;
  }
  std::cout << app.help();
  return aom::app::kExitOk;
}
