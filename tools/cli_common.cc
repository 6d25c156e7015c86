#include "cli_common.h"

#include <iostream>

namespace axzb::cli {

int Fail(const std::string& message) {
  std::cerr << "axzb: error: " << message << "\n";
  return 1;
}

void AddSimulationOptions(CLI::App* app, SimulationArgs* args) {
  app->add_option("--case", args->noise_case, "noise case: 1 none, 2 on A, 3 on B, 4 on A and B")
      ->capture_default_str();
  app->add_option("--stations,-n", args->stations, "number of robot stations")->capture_default_str();
  app->add_option("--seed", args->seed, "random seed; the same seed gives the same data")
      ->capture_default_str();
  app->add_option("--noise", args->distribution, "noise distribution: uniform (the paper's) or gaussian")
      ->capture_default_str();
  app->add_option("--rotation-sigma-deg", args->rotation_sigma_deg,
                  "rotation noise standard deviation per axis, degrees (paper: 0.5/sqrt(3))")
      ->capture_default_str();
  app->add_option("--translation-sigma", args->translation_sigma,
                  "translation noise standard deviation per axis, mm (paper: 1/sqrt(3))")
      ->capture_default_str();
  app->add_option("--robot", args->robot, "robot model: puma560 (the paper's) or ur5")
      ->capture_default_str();
}

}  // namespace axzb::cli
