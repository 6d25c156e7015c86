#include "axzb/core/labelled_problem.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>

#include "axzb/core/validate.h"

namespace axzb {

namespace {

bool ValidLevel(const NoiseLevel& l) {
  return std::isfinite(l.rotation_rad) && std::isfinite(l.translation) && l.rotation_rad >= 0.0 &&
         l.translation >= 0.0;
}

// One edit apart (Damerau: insertion, deletion, substitution, transposition).
bool OneEditApart(const std::string& a, const std::string& b) {
  if (a == b) return false;
  const size_t n = a.size(), m = b.size();
  if (n == m) {
    std::vector<size_t> diff;
    for (size_t i = 0; i < n; ++i) {
      if (a[i] != b[i]) diff.push_back(i);
    }
    if (diff.size() == 1) return true;
    return diff.size() == 2 && diff[1] == diff[0] + 1 && a[diff[0]] == b[diff[1]] &&
           a[diff[1]] == b[diff[0]];
  }
  if (n + 1 != m && m + 1 != n) return false;
  const std::string& shorter = n < m ? a : b;
  const std::string& longer = n < m ? b : a;
  size_t i = 0;
  while (i < shorter.size() && shorter[i] == longer[i]) ++i;
  return shorter.compare(i, std::string::npos, longer, i + 1, std::string::npos) == 0;
}

// "cam_1" -> ("cam_", true) when it ends in digits.
std::pair<std::string, bool> NumberedPrefix(const std::string& s) {
  size_t end = s.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(s[end - 1]))) --end;
  return {s.substr(0, end), end < s.size()};
}

}  // namespace

LabelledProblem ToLabelled(const Problem& problem) {
  LabelledProblem out;
  out.x_labels = {kDefaultXLabel};
  out.z_labels = {kDefaultZLabel};
  for (const PosePair& pair : problem.pairs) out.pairs.push_back({pair.A, pair.B, 0, 0});
  out.noise = problem.noise;
  return out;
}

std::optional<NoiseModel> NoiseOfPair(const LabelledProblem& problem, size_t m) {
  const LabelledPair& pair = problem.pairs[m];
  const auto entry = [&](const std::string& label) -> const LabelNoise* {
    const auto it = problem.per_label.find(label);
    return it == problem.per_label.end() ? nullptr : &it->second;
  };
  const LabelNoise* z = entry(problem.z_labels[pair.z]);
  const LabelNoise* x = entry(problem.x_labels[pair.x]);
  if (!problem.noise && !z && !x) return std::nullopt;
  NoiseModel model = problem.noise.value_or(NoiseModel{});
  for (const LabelNoise* e : {x, z}) {  // z last: it overrides x
    if (!e) continue;
    if (e->A) model.A = *e->A;
    if (e->B) model.B = *e->B;
  }
  return model;
}

Problem PairProblem(const LabelledProblem& problem, int x, int z) {
  Problem out;
  for (size_t m = 0; m < problem.pairs.size(); ++m) {
    const LabelledPair& pair = problem.pairs[m];
    if (pair.x != x || pair.z != z) continue;
    out.pairs.push_back({pair.A, pair.B});
    if (!out.noise) out.noise = NoiseOfPair(problem, m);
  }
  return out;
}

Check CheckLabelledProblem(const LabelledProblem& problem) {
  const auto invalid = [](std::string message) {
    return Check::Fail(Status::kInvalidInput, std::move(message));
  };
  if (problem.x_labels.empty() || problem.z_labels.empty()) {
    return invalid("labels: need at least one X label and one Z label");
  }
  std::set<std::string> x_set, z_set;
  for (const auto& [labels, set, side] :
       {std::tuple{&problem.x_labels, &x_set, "x"}, std::tuple{&problem.z_labels, &z_set, "z"}}) {
    for (const std::string& label : *labels) {
      if (label.empty()) return invalid(std::string("labels: an empty ") + side + " label");
      if (!set->insert(label).second) {
        return invalid(std::string("labels: the ") + side + " label '" + label + "' appears twice");
      }
    }
  }
  for (const std::string& label : problem.x_labels) {
    if (z_set.count(label)) {
      return invalid("labels: '" + label + "' is used as an X (pairs[...].x) and as a Z (pairs[...].z); "
                     "an unknown is one or the other");
    }
  }
  std::vector<PosePair> poses;
  for (size_t m = 0; m < problem.pairs.size(); ++m) {
    const LabelledPair& pair = problem.pairs[m];
    const std::string where = "pairs[" + std::to_string(m) + "]";
    if (pair.x < 0 || pair.x >= static_cast<int>(problem.x_labels.size())) {
      return invalid(where + ".x: not one of the problem's X labels");
    }
    if (pair.z < 0 || pair.z >= static_cast<int>(problem.z_labels.size())) {
      return invalid(where + ".z: not one of the problem's Z labels");
    }
    poses.push_back({pair.A, pair.B});
  }
  if (const Check pairs = CheckPairs(poses, 1); !pairs.ok()) return pairs;
  if (problem.noise) {
    if (const Check noise = CheckNoise(*problem.noise); !noise.ok()) return noise;
  }
  for (const auto& [label, levels] : problem.per_label) {
    if (!x_set.count(label) && !z_set.count(label)) {
      return invalid("noise.per_label: '" + label + "' is not a label of any pair");
    }
    for (const auto& [side, level] : {std::pair{"A", &levels.A}, std::pair{"B", &levels.B}}) {
      if (*level && !ValidLevel(**level)) {
        return invalid("noise.per_label." + label + "." + side + ": levels must be finite and >= 0");
      }
    }
  }
  return Check::Ok();
}

std::vector<std::string> LabelTypoWarnings(const LabelledProblem& problem) {
  std::map<std::string, int> uses;
  for (const LabelledPair& pair : problem.pairs) {
    ++uses[problem.x_labels[pair.x]];
    ++uses[problem.z_labels[pair.z]];
  }
  std::vector<std::string> labels = problem.x_labels;
  labels.insert(labels.end(), problem.z_labels.begin(), problem.z_labels.end());
  std::vector<std::string> warnings;
  for (const std::string& rare : labels) {
    for (const std::string& common : labels) {
      if (!OneEditApart(rare, common) || !(uses[rare] < uses[common])) continue;
      const auto [p, numbered] = NumberedPrefix(rare);
      const auto [q, other_numbered] = NumberedPrefix(common);
      if (numbered && other_numbered && p == q) continue;
      warnings.push_back("label '" + rare + "' (" + std::to_string(uses[rare]) +
                         " measurements) differs by one character from '" + common + "' (" +
                         std::to_string(uses[common]) + "): a typo?");
      break;
    }
  }
  return warnings;
}

}  // namespace axzb
