// The one list of methods: names, minimum data and properties. The CLI, the
// study, the benchmarks, the tests, the bindings and each solver's own input
// check read it, so adding a solver is its own file pair, one entry here (in
// method.cc) and one line in the dispatcher (calibration/solve.cc).
#ifndef AXZB_SOLVERS_METHOD_H_
#define AXZB_SOLVERS_METHOD_H_

#include <optional>
#include <string>
#include <vector>

namespace axzb {

enum class Method {
  kKronecker,       // the paper's algorithm 1, unit-invariant, kronecker.h
  kKroneckerPaper,  // the paper's algorithm 1 exactly as printed, kronecker_paper.h
  kZhuang,          // Zhuang, Roth, Sudhakar 1994 quaternion method, zhuang.h
  kDornaika,        // Dornaika, Horaud 1998 closed form, dornaika.h
  kDornaikaLm,      // Dornaika, Horaud 1998 Levenberg-Marquardt, dornaika_lm.h
  kMl,              // maximum likelihood under the noise model, ml.h
  kMpso,            // the paper's algorithm 2, particle swarm with mutation, mpso.h
  kShah,            // Shah 2013 Kronecker product, as OpenCV's SHAH, shah.h
  kLi,              // Li, Wang, Wu 2010 Kronecker least squares, as OpenCV's LI, li.h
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

}  // namespace axzb

#endif  // AXZB_SOLVERS_METHOD_H_
