#include "axzb/calibration/named_options.h"

namespace axzb {

StatusOr<CalibrateOptions> ToCalibrateOptions(const NamedCalibrateOptions& named) {
  CalibrateOptions out;
  const std::optional<Method> method = StringToMethod(named.method);
  if (!method) {
    return Check::Fail(Status::kInvalidOptions,
                            "unknown method '" + named.method + "' (known: " + MethodNames() + ")");
  }
  CalibrateOptions& o = out;
  o.method = *method;
  o.robust = named.robust;
  o.invert_A = named.invert_A;
  o.invert_B = named.invert_B;
  o.repeat = named.repeat;
  o.certify = named.certify;
  o.rigid_cell = named.rigid_cell;
  o.caller = named.caller;
  o.solver.mpso = named.mpso;
  if (named.mpso_range_tx) {
    o.solver.mpso.range_tX = MpsoBox::Cube(named.mpso_range_tx->first, named.mpso_range_tx->second);
  }
  if (named.mpso_range_tz) {
    o.solver.mpso.range_tZ = MpsoBox::Cube(named.mpso_range_tz->first, named.mpso_range_tz->second);
  }
  return out;
}

}  // namespace axzb
