// The one list of methods, and the one dispatcher.
//
// The CLI, the study, the benchmarks, the tests and the bindings enumerate
// methods only through AllMethods(), so adding a solver is its own file pair
// plus one entry in the table of method.cc (and its options in
// SolverOptions, if it has any).
#ifndef AXZB_CALIBRATION_METHOD_H_
#define AXZB_CALIBRATION_METHOD_H_

#include <optional>
#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/solvers/dornaika.h"
#include "axzb/solvers/dornaika_lm.h"
#include "axzb/solvers/kronecker.h"
#include "axzb/solvers/kronecker_paper.h"
#include "axzb/solvers/li.h"
#include "axzb/solvers/ml.h"
#include "axzb/solvers/mpso.h"
#include "axzb/solvers/result.h"
#include "axzb/solvers/shah.h"
#include "axzb/solvers/zhuang.h"

namespace axzb {

enum class Method {
  kKronecker,       // the paper's algorithm 1, unit-invariant, see kronecker.h
  kKroneckerPaper,  // the paper's algorithm 1 exactly as printed
  kZhuang,          // Zhuang, Roth, Sudhakar 1994 quaternion method, see zhuang.h
  kDornaika,        // Dornaika, Horaud 1998 closed form, see dornaika.h
  kDornaikaLm,      // Dornaika, Horaud 1998 Levenberg-Marquardt, see dornaika_lm.h
  kMl,              // maximum likelihood under the noise model, see ml.h
  kMpso,            // the paper's algorithm 2, particle swarm with mutation, see mpso.h
  kShah,            // Shah 2013 Kronecker product, as OpenCV's SHAH, see shah.h
  kLi,              // Li, Wang, Wu 2010 Kronecker least squares, as OpenCV's LI, see li.h
};

// Options of every solver, composed (never inherited); each solver reads its
// own member.
struct SolverOptions {
  KroneckerOptions kronecker;
  ZhuangOptions zhuang;
  DornaikaOptions dornaika;
  DornaikaLmOptions dornaika_lm;
  MlOptions ml;
  MpsoOptions mpso;
  ShahOptions shah;
  LiOptions li;
  bool IsValid(std::string* error) const;
};

struct MethodInfo {
  Method method;
  const char* name;         // as on the command line: "kronecker-paper"
  const char* description;  // one line, for --help
  int min_pairs;            // fewer pairs are rejected with kTooFewPairs
  // The result does not depend on the length unit of the data (beyond
  // rounding). False for faithful reproductions of unit-dependent papers.
  bool unit_invariant;
  // Closed forms return the exact X, Z on noise-free data to rounding;
  // stochastic or iterative searches to their tolerance.
  bool exact_on_noise_free_data;
};

// Every method, in a fixed order (the order of the Method enum).
const std::vector<MethodInfo>& AllMethods();
const MethodInfo& GetMethodInfo(Method method);

const char* MethodToString(Method method);
// std::nullopt for an unknown name.
std::optional<Method> StringToMethod(const std::string& name);
// "kronecker, kronecker-paper, ..." for error messages and --help.
std::string MethodNames();

// Runs `method` on `problem`. Validates the options and the noise model (so
// that methods which ignore the model reject a bad one too); the pairs are
// the solver's to check. No post-processing; see Calibrate() in calibrate.h
// for the full path.
CalibrationResult Solve(Method method, const Problem& problem,
                        const SolverOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CALIBRATION_METHOD_H_
