#include "axzb/app/pose_csv_folder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <system_error>

#include "axzb/app/internal/text.h"
#include "axzb/app/text_files.h"
#include "axzb/core/matrices.h"

namespace axzb {

namespace fs = std::filesystem;

namespace {

using internal::InvalidInput;
using internal::ParseDouble;
using internal::Quote;
using internal::Trim;

// The values of a line: comma separated when it has a comma, else white
// space separated; one trailing separator dropped.
std::vector<std::string> Fields(const std::string& line) {
  if (line.find(',') == std::string::npos) return internal::Tokens(line);
  std::vector<std::string> fields;
  size_t begin = 0;
  while (true) {
    const size_t comma = line.find(',', begin);
    fields.push_back(Trim(line.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin)));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (fields.size() > 1 && fields.back().empty()) fields.pop_back();
  return fields;
}

bool NoNumber(const std::vector<std::string>& fields) {
  return std::none_of(fields.begin(), fields.end(),
                      [](const std::string& f) { return ParseDouble(f).has_value(); });
}

// A file name tag_T_cam_C_S.csv: (T, C, S); nullopt for any other name.
struct PairFile {
  long long tag = 0;
  long long cam = 0;
  char side = 'A';
};

std::optional<long long> Digits(const std::string& s) {
  if (s.empty() || s.size() > 9 ||
      !std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); })) {
    return std::nullopt;
  }
  return std::stoll(s);
}

std::optional<PairFile> ParseName(const std::string& name) {
  const std::string prefix = "tag_", middle = "_cam_";
  if (name.size() < 6 || name.compare(0, prefix.size(), prefix) != 0 ||
      !internal::EndsWith(name, ".csv")) {
    return std::nullopt;
  }
  const std::string stem = name.substr(0, name.size() - 4);  // tag_T_cam_C_S
  if (stem.size() < 2 || stem[stem.size() - 2] != '_') return std::nullopt;
  const char side = stem.back();
  if (side != 'A' && side != 'B') return std::nullopt;
  const std::string core = stem.substr(prefix.size(), stem.size() - prefix.size() - 2);  // T_cam_C
  const size_t at = core.find(middle);
  if (at == std::string::npos) return std::nullopt;
  const std::optional<long long> tag = Digits(core.substr(0, at));
  const std::optional<long long> cam = Digits(core.substr(at + middle.size()));
  if (!tag || !cam) return std::nullopt;
  return PairFile{*tag, *cam, side};
}

}  // namespace

StatusOr<std::vector<Rigid3>> ParsePoseCsv(const std::string& text, const std::string& name) {
  std::vector<Rigid3> poses;
  bool first = true;
  size_t begin = 0;
  for (int line_number = 1; begin <= text.size(); ++line_number) {
    const size_t end = std::min(text.find('\n', begin), text.size());
    std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    line = Trim(line);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = Fields(line);
    const bool header = first && NoNumber(fields);
    first = false;
    if (header) continue;
    const std::string where = name + ": line " + std::to_string(line_number) + " (row " +
                              std::to_string(poses.size() + 1) + ")";
    if (fields.size() != 7) {
      return InvalidInput(where + ": " + std::to_string(fields.size()) +
                          " values, expected 7 (w,x,y,z,px,py,pz: a unit quaternion, then the position)");
    }
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const std::optional<double> value = ParseDouble(fields[k]);
      if (!value) return InvalidInput(where + ": value " + std::to_string(k + 1) + " " + Quote(fields[k]) + " is not a number");
      if (!std::isfinite(*value)) {
        return InvalidInput(where + ": value " + std::to_string(k + 1) + " " + Quote(fields[k]) + " is not finite");
      }
      v[k] = *value;
    }
    const StatusOr<Eigen::Matrix3d> R = QuaternionToRotation(v[0], v[1], v[2], v[3], where);
    if (!R.ok()) return R.check;
    poses.emplace_back(R.value, Eigen::Vector3d(v[4], v[5], v[6]));
  }
  return poses;
}

StatusOr<LabelledProblem> ReadPoseCsvFolder(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return InvalidInput("'" + dir + "' is not a folder");
  // (tag, cam) -> the file of each side.
  std::map<std::pair<long long, long long>, std::map<char, std::string>> files;
  int other_csv = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const std::optional<PairFile> parsed = ParseName(name);
    if (!parsed) {
      if (internal::EndsWith(name, ".csv")) ++other_csv;
      continue;
    }
    std::string& slot = files[{parsed->tag, parsed->cam}][parsed->side];
    if (!slot.empty()) {
      const std::string a = std::min(slot, name), b = std::max(slot, name);
      return InvalidInput(dir + ": " + Quote(a) + " and " + Quote(b) + " name the same pair (tag_" +
                          std::to_string(parsed->tag) + ", cam_" + std::to_string(parsed->cam) + ")");
    }
    slot = name;
  }
  if (ec) return InvalidInput(dir + ": cannot list the folder (" + ec.message() + ")");
  if (files.empty()) {
    return InvalidInput(dir + ": no tag_T_cam_C_A.csv and tag_T_cam_C_B.csv files (T, C integers)" +
                        (other_csv > 0 ? " among its " + std::to_string(other_csv) + " .csv files" : std::string()));
  }
  struct Measurements {
    long long tag, cam;
    std::vector<Rigid3> A, B;
  };
  std::vector<Measurements> read;
  for (const auto& [key, sides] : files) {
    for (const auto& [side, name] : sides) {
      const char other = side == 'A' ? 'B' : 'A';
      if (!sides.count(other)) {
        std::string partner = name;
        partner[partner.size() - 5] = other;
        return InvalidInput((fs::path(dir) / name).string() + ": no partner " + Quote(partner) +
                            " in the folder (row i of the A and the B file is one measurement)");
      }
    }
    std::vector<Rigid3> poses[2];
    std::string paths[2];
    for (int s = 0; s < 2; ++s) {
      paths[s] = (fs::path(dir) / sides.at(s == 0 ? 'A' : 'B')).string();
      const StatusOr<std::string> text = ReadDatasetFile(paths[s]);
      if (!text.ok()) return text.check;
      StatusOr<std::vector<Rigid3>> parsed = ParsePoseCsv(text.value, paths[s]);
      if (!parsed.ok()) return parsed.check;
      poses[s] = std::move(parsed.value);
    }
    if (poses[0].size() != poses[1].size()) {
      const int longer = poses[0].size() > poses[1].size() ? 0 : 1;
      const auto rows = [](size_t n) { return std::to_string(n) + (n == 1 ? " row" : " rows"); };
      return InvalidInput(paths[longer] + ": row " + std::to_string(poses[1 - longer].size() + 1) +
                          " has no partner: " + sides.at(longer == 0 ? 'B' : 'A') + " has " +
                          rows(poses[1 - longer].size()) + ", this file " + rows(poses[longer].size()) +
                          " (row i of the A and the B file is one measurement)");
    }
    if (!poses[0].empty()) read.push_back({key.first, key.second, std::move(poses[0]), std::move(poses[1])});
  }
  if (read.empty()) return InvalidInput(dir + ": every tag_T_cam_C_A.csv / _B.csv file is empty (no measurement)");
  LabelledProblem out;
  std::map<long long, int> tag_index, cam_index;
  for (const Measurements& m : read) {
    tag_index[m.tag] = 0;
    cam_index[m.cam] = 0;
  }
  for (auto& [tag, index] : tag_index) {
    index = static_cast<int>(out.x_labels.size());
    out.x_labels.push_back("tag_" + std::to_string(tag));
  }
  for (auto& [cam, index] : cam_index) {
    index = static_cast<int>(out.z_labels.size());
    out.z_labels.push_back("cam_" + std::to_string(cam));
  }
  for (const Measurements& m : read) {
    const int x = tag_index.at(m.tag), z = cam_index.at(m.cam);
    for (size_t i = 0; i < m.A.size(); ++i) out.pairs.push_back({m.A[i], m.B[i], x, z});
  }
  return out;
}

}  // namespace axzb
