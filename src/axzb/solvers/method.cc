#include "axzb/solvers/method.h"

#include <cstdlib>

namespace axzb {

const std::vector<MethodInfo>& AllMethods() {
  static const std::vector<MethodInfo> table = {
      {Method::kKronecker, "kronecker",
       "paper's algorithm 1 (Kronecker product + TLS), rows balanced by the "
       "noise ratio (unit-invariant), projected, translations re-solved",
       3, true, true},
      {Method::kKroneckerPaper, "kronecker-paper",
       "paper's algorithm 1 exactly as printed (TLS, then SO(3) projection); "
       "depends on the length unit",
       3, false, true},
      {Method::kZhuang, "zhuang",
       "Zhuang, Roth, Sudhakar 1994: linear quaternion system for the "
       "rotations, then translations; rejects A rotations of angle pi",
       3, true, true},
      {Method::kDornaika, "dornaika",
       "Dornaika, Horaud 1998 closed form: rotations from the SVD of a 4x4 "
       "quaternion matrix, then translations",
       3, true, true},
      {Method::kDornaikaLm, "dornaika-lm",
       "Dornaika, Horaud 1998 nonlinear (Levenberg-Marquardt) from zhuang; "
       "its weight lambda makes it depend on the length unit",
       3, false, true},
      {Method::kMl, "ml",
       "maximum likelihood under the noise model (Ceres, SE(3)), started from "
       "kronecker, with its uncertainty; the default",
       3, true, true},
      {Method::kMpso, "mpso",
       "paper's algorithm 2: particle swarms with mutation over two quaternions "
       "and two translations, from data-derived ranges, LM polish; seeded",
       3, true, false},
      {Method::kShah, "shah",
       "Shah 2013 (as OpenCV's CALIB_ROBOT_WORLD_HAND_EYE_SHAH): rotations from "
       "the SVD of a sum of Kronecker products, then translations",
       3, true, true},
      {Method::kLi, "li",
       "Li, Wang, Wu 2010 (as OpenCV's CALIB_ROBOT_WORLD_HAND_EYE_LI): Kronecker "
       "system by linear least squares, then SO(3) projection; depends on the "
       "length unit",
       3, false, true},
  };
  return table;
}

const MethodInfo& GetMethodInfo(Method method) {
  for (const MethodInfo& info : AllMethods()) {
    if (info.method == method) return info;
  }
  std::abort();  // a Method without a table entry is a bug
}

const char* MethodToString(Method method) { return GetMethodInfo(method).name; }

std::optional<Method> StringToMethod(const std::string& name) {
  for (const MethodInfo& info : AllMethods()) {
    if (name == info.name) return info.method;
  }
  return std::nullopt;
}

std::string MethodNames() {
  std::string names;
  for (const MethodInfo& info : AllMethods()) {
    if (!names.empty()) names += ", ";
    names += info.name;
  }
  return names;
}

}  // namespace axzb
