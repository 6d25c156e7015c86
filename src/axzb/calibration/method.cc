#include "axzb/calibration/method.h"

#include <cstdlib>
#include <functional>

#include "axzb/core/validate.h"

namespace axzb {
namespace {

struct Entry {
  MethodInfo info;
  std::function<CalibrationResult(const Problem&, const SolverOptions&)> solve;
};

const std::vector<Entry>& Table() {
  static const std::vector<Entry> table = {
      {{Method::kKronecker, "kronecker",
        "paper's algorithm 1 (Kronecker product + TLS), rows balanced by the "
        "noise ratio (unit-invariant), projected, translations re-solved",
        3, true, true},
       [](const Problem& p, const SolverOptions& o) {
         return SolveKronecker(p, o.kronecker);
       }},
      {{Method::kKroneckerPaper, "kronecker-paper",
        "paper's algorithm 1 exactly as printed (TLS, then SO(3) projection); "
        "depends on the length unit",
        3, false, true},
       [](const Problem& p, const SolverOptions&) {
         return SolveKroneckerPaper(p.pairs);
       }},
      {{Method::kZhuang, "zhuang",
        "Zhuang, Roth, Sudhakar 1994: linear quaternion system for the "
        "rotations, then translations; rejects A rotations of angle pi",
        3, true, true},
       [](const Problem& p, const SolverOptions& o) { return SolveZhuang(p, o.zhuang); }},
      {{Method::kDornaika, "dornaika",
        "Dornaika, Horaud 1998 closed form: rotations from the SVD of a 4x4 "
        "quaternion matrix, then translations",
        3, true, true},
       [](const Problem& p, const SolverOptions& o) { return SolveDornaika(p, o.dornaika); }},
      {{Method::kDornaikaLm, "dornaika-lm",
        "Dornaika, Horaud 1998 nonlinear (Levenberg-Marquardt) from zhuang; "
        "its weight lambda makes it depend on the length unit",
        3, false, true},
       [](const Problem& p, const SolverOptions& o) {
         return SolveDornaikaLm(p, o.dornaika_lm);
       }},
      {{Method::kMl, "ml",
        "maximum likelihood under the noise model (Ceres, SE(3)), started from "
        "kronecker, with its uncertainty; the default",
        3, true, true},
       [](const Problem& p, const SolverOptions& o) { return SolveMl(p, o.ml); }},
      {{Method::kMpso, "mpso",
        "paper's algorithm 2: particle swarms with mutation over two quaternions "
        "and two translations, from data-derived ranges, LM polish; seeded",
        3, true, false},
       [](const Problem& p, const SolverOptions& o) { return SolveMpso(p, o.mpso); }},
      {{Method::kShah, "shah",
        "Shah 2013 (as OpenCV's CALIB_ROBOT_WORLD_HAND_EYE_SHAH): rotations from "
        "the SVD of a sum of Kronecker products, then translations",
        3, true, true},
       [](const Problem& p, const SolverOptions& o) { return SolveShah(p, o.shah); }},
      {{Method::kLi, "li",
        "Li, Wang, Wu 2010 (as OpenCV's CALIB_ROBOT_WORLD_HAND_EYE_LI): Kronecker "
        "system by linear least squares, then SO(3) projection; depends on the "
        "length unit",
        3, false, true},
       [](const Problem& p, const SolverOptions& o) { return SolveLi(p, o.li); }},
  };
  return table;
}

}  // namespace

bool SolverOptions::IsValid(std::string* error) const {
  return kronecker.IsValid(error) && zhuang.IsValid(error) && dornaika.IsValid(error) &&
         dornaika_lm.IsValid(error) && ml.IsValid(error) &&
         mpso.IsValid(error) && shah.IsValid(error) && li.IsValid(error);
}

const std::vector<MethodInfo>& AllMethods() {
  static const std::vector<MethodInfo> infos = [] {
    std::vector<MethodInfo> v;
    for (const Entry& e : Table()) v.push_back(e.info);
    return v;
  }();
  return infos;
}

const MethodInfo& GetMethodInfo(Method method) {
  for (const Entry& e : Table()) {
    if (e.info.method == method) return e.info;
  }
  std::abort();  // a Method without a table entry is a bug
}

const char* MethodToString(Method method) { return GetMethodInfo(method).name; }

std::optional<Method> StringToMethod(const std::string& name) {
  for (const Entry& e : Table()) {
    if (name == e.info.name) return e.info.method;
  }
  return std::nullopt;
}

std::string MethodNames() {
  std::string names;
  for (const Entry& e : Table()) {
    if (!names.empty()) names += ", ";
    names += e.info.name;
  }
  return names;
}

CalibrationResult Solve(Method method, const Problem& problem,
                        const SolverOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  if (problem.noise) {
    const Check noise = CheckNoise(*problem.noise);
    if (!noise.ok()) return Failure(noise.status, noise.message);
  }
  for (const Entry& e : Table()) {
    if (e.info.method == method) return e.solve(problem, options);
  }
  return Failure(Status::kInvalidOptions, "unknown method");
}

}  // namespace axzb
