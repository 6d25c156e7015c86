// The solvers' cores: the public SolveX functions validate their input once
// (input.h) and call these, which trust it (valid options, pairs, noise
// model and observable motion, at least the method's minimum of pairs). The
// dispatcher (calibration/solve.h), Calibrate, the robust path and the
// diagnostics call the cores after their own single validation; one core
// calls another (ml starts from kronecker, dornaika-lm from zhuang).
#ifndef AXZB_SOLVERS_INTERNAL_CORES_H_
#define AXZB_SOLVERS_INTERNAL_CORES_H_

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/solvers/dornaika.h"
#include "axzb/solvers/dornaika_lm.h"
#include "axzb/solvers/kronecker.h"
#include "axzb/solvers/kronecker_paper.h"
#include "axzb/solvers/li.h"
#include "axzb/solvers/ml.h"
#include "axzb/solvers/mpso.h"
#include "axzb/solvers/shah.h"
#include "axzb/solvers/solution.h"
#include "axzb/solvers/zhuang.h"

namespace axzb::internal {

Solution<KroneckerSummary> KroneckerCore(const Problem& problem, const KroneckerOptions& options);
Solution<KroneckerPaperSummary> KroneckerPaperCore(const Problem& problem,
                                                   const KroneckerPaperOptions& options);
Solution<ZhuangSummary> ZhuangCore(const Problem& problem, const ZhuangOptions& options);
Solution<DornaikaSummary> DornaikaCore(const Problem& problem, const DornaikaOptions& options);
Solution<DornaikaLmSummary> DornaikaLmCore(const Problem& problem,
                                           const DornaikaLmOptions& options);
Solution<MlSummary> MlCore(const Problem& problem, const MlOptions& options);
// Also trusts X0 and Z0 to be valid rigid transforms.
Solution<MlSummary> RefineMlCore(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                                 const MlOptions& options);
Solution<MpsoSummary> MpsoCore(const Problem& problem, const MpsoOptions& options);
Solution<ShahSummary> ShahCore(const Problem& problem, const ShahOptions& options);
Solution<LiSummary> LiCore(const Problem& problem, const LiOptions& options);

}  // namespace axzb::internal

#endif  // AXZB_SOLVERS_INTERNAL_CORES_H_
