// Several cameras and several targets: labelled unknowns.
//
//     A_m X_{x(m)} = Z_{z(m)} B_m,        m = 1..M
//
// Each measurement names its X-side unknown and its Z-side unknown by a
// label (docs/formats.md, "Several cameras and targets"). Eye-to-hand with
// several fixed cameras: one X = target_from_flange per target, one
// Z = camera_from_base per camera, A_m = camera_from_target. Eye-in-hand
// rig: one X = camera_from_flange per camera, one Z = target_from_base per
// target, A_m = target_from_camera. A problem with one label of each kind
// is the Problem of problem.h (the labels "X" and "Z").
//
// Noise: a default model (problem.h), overridden per label. For side S (A or
// B) of measurement m, the level is that of its z label's entry if it gives
// S, else its x label's entry if it gives S, else the default's.
#ifndef AXZB_CORE_LABELLED_PROBLEM_H_
#define AXZB_CORE_LABELLED_PROBLEM_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"

namespace axzb {

// One measurement: the two poses and the indices of its unknowns into
// LabelledProblem::x_labels and z_labels.
struct LabelledPair {
  Rigid3 A;
  Rigid3 B;
  int x = 0;
  int z = 0;
};

// A label's own noise levels; an absent side keeps the default's.
struct LabelNoise {
  std::optional<NoiseLevel> A;
  std::optional<NoiseLevel> B;
};

struct LabelledProblem {
  std::vector<std::string> x_labels;  // distinct, non-empty
  std::vector<std::string> z_labels;  // distinct, non-empty, none an x label
  std::vector<LabelledPair> pairs;
  std::optional<NoiseModel> noise;            // the default (problem.h)
  std::map<std::string, LabelNoise> per_label;  // keyed by x or z label
};

// The labels of an unlabelled problem.
inline const char* kDefaultXLabel = "X";
inline const char* kDefaultZLabel = "Z";

// A Problem as a labelled one (labels "X" and "Z").
LabelledProblem ToLabelled(const Problem& problem);

// The measurements of one (x, z) pair of unknowns as a Problem, with the
// noise model of that pair (when the problem has any model).
Problem PairProblem(const LabelledProblem& problem, int x, int z);

// The noise model of measurement m (header); nullopt when the problem has
// no model at all (neither a default nor a per-label entry).
std::optional<NoiseModel> NoiseOfPair(const LabelledProblem& problem, size_t m);

// The structure checks of a labelled problem, naming the label or the
// measurement ("pairs[3].x"): at least one label of each kind; labels
// non-empty and distinct; no label used as an X and as a Z; indices in
// range; per_label keys that are labels, with sane levels; every pose valid
// (validate.h). Observability is not judged here (the measurement graph,
// calibration/labelled.h, does).
Check CheckLabelledProblem(const LabelledProblem& problem);

// Labels that differ from another label of the problem by one edit (an
// insertion, a deletion, a substitution, or two swapped neighbours) and are
// used by fewer measurements than it: likely typos, one warning each
// ("label 'cam_l' (3 measurements) differs by one character from 'cam_1'
// (120)"). Labels of the form <prefix><number> that differ only in the
// number are not typos of each other (cam_1, cam_2).
std::vector<std::string> LabelTypoWarnings(const LabelledProblem& problem);

}  // namespace axzb

#endif  // AXZB_CORE_LABELLED_PROBLEM_H_
