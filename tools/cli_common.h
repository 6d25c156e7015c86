// Shared pieces of the axzb command line: each subcommand lives in its own
// cli_<name>.cc, registers its options on the app and returns the function
// that runs it. Subcommands are thin: they fill the library's options, call
// the library and print. No logic of their own.
#ifndef AXZB_TOOLS_CLI_COMMON_H_
#define AXZB_TOOLS_CLI_COMMON_H_

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "axzb/simulation/named_options.h"
#include "axzb/simulation/simulator.h"

namespace axzb::cli {

constexpr const char* kConvention =
    "Equation: A_i X = Z B_i for every station i, 4x4 rigid transforms.\n"
    "  A_i = world_from_camera: the camera's pose in the world/target frame\n"
    "  B_i = base_from_flange:  the flange pose in the robot base frame\n"
    "  X   = camera_from_flange (hand-eye), Z = world_from_base (robot-world)\n"
    "OpenCV / PnP poses (camera_from_target) need --invert-A; poses given as\n"
    "flange_from_base need --invert-B. Translations in any one unit.";

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command AddCalibrateCommand(CLI::App* parent);
Command AddCalibrateImagesCommand(CLI::App* parent);
Command AddSimulateImagesCommand(CLI::App* parent);
Command AddSimulateCommand(CLI::App* parent);
Command AddDemoCommand(CLI::App* parent);
Command AddStudyCommand(CLI::App* parent);
Command AddPlanCommand(CLI::App* parent);
Command AddCheckCommand(CLI::App* parent);
Command AddUpdateCommand(CLI::App* parent);

// Prints "axzb: error: <message>" on one line; returns the exit status 1.
int Fail(const std::string& message);

// The simulation options of simulate and demo: robot, noise case,
// distribution and levels, stations, seed (the library's named form,
// simulation/named_options.h).
using SimulationArgs = NamedSimulationOptions;
void AddSimulationOptions(CLI::App* app, SimulationArgs* args);

}  // namespace axzb::cli

#endif  // AXZB_TOOLS_CLI_COMMON_H_
