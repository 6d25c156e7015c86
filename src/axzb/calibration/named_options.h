// Calibrate's options as a user names them (the CLI's flags of `axzb
// calibrate`, the keywords of the Python calibrate): the method by name,
// the mpso search ranges as one interval per translation. One mapping onto
// CalibrateOptions.
#ifndef AXZB_CALIBRATION_NAMED_OPTIONS_H_
#define AXZB_CALIBRATION_NAMED_OPTIONS_H_

#include <optional>
#include <string>
#include <utility>

#include "axzb/calibration/calibrate.h"
#include "axzb/core/status.h"

namespace axzb {

struct NamedCalibrateOptions {
  std::string method = MethodToString(CalibrateOptions().method);  // method.h names
  bool robust = false;
  bool invert_A = false;
  bool invert_B = false;
  int repeat = 1;
  // Certify the global optimality of the chordal cost (calibrate.h, step 8).
  bool certify = false;
  // Labelled problems: the strict model (calibrate.h rigid_cell).
  bool rigid_cell = false;
  // Who called: messages name options in the caller's words.
  Caller caller = Caller::kCpp;
  // The mpso options (seed, particles, swarms, iterations, threads, polish,
  // ...); its ranges are set from the intervals below when given.
  MpsoOptions mpso;
  // [lo, hi] of every component of t_X and of t_Z (MpsoBox::Cube); absent:
  // derived from the data.
  std::optional<std::pair<double, double>> mpso_range_tx;
  std::optional<std::pair<double, double>> mpso_range_tz;
};

// kInvalidOptions "unknown method 'x' (known: ...)" for a name method.h does
// not know. The other options are checked by Calibrate (CalibrateOptions::IsValid).
StatusOr<CalibrateOptions> ToCalibrateOptions(const NamedCalibrateOptions& named);

}  // namespace axzb

#endif  // AXZB_CALIBRATION_NAMED_OPTIONS_H_
