#include "axzb/app/pose_input.h"

#include <filesystem>
#include <system_error>
#include <variant>

#include "axzb/app/internal/text.h"
#include "axzb/app/pose_csv_folder.h"
#include "axzb/app/text_files.h"

namespace axzb {

StatusOr<PoseInput> ReadPoseInput(const std::string& path) {
  std::error_code ec;
  if (path != "-" && std::filesystem::is_directory(path, ec)) {
    StatusOr<LabelledProblem> folder = ReadPoseCsvFolder(path);
    if (!folder.ok()) return folder.check;
    return PoseInput(std::move(folder.value));
  }
  const StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.check;
  StatusOr<PoseInput> input = ParsePoseInputJson(text.value);
  if (!input.ok()) return internal::WithPrefix(path, input.check);
  return input;
}

StatusOr<PoseInput> WithNoiseModel(PoseInput input, const std::string& noise_json) {
  const StatusOr<LabelledNoise> noise = ParseLabelledNoiseJson(noise_json);
  if (!noise.ok()) return noise.check;
  if (auto* problem = std::get_if<Problem>(&input)) {
    if (!noise.value.per_label.empty()) {
      return internal::InvalidInput(
          "noise.per_label: per-label noise needs labelled pairs (\"x\", \"z\" in pairs)");
    }
    problem->noise = noise.value.noise;
    return input;
  }
  LabelledProblem& labelled = std::get<LabelledProblem>(input);
  labelled.noise = noise.value.noise;
  labelled.per_label = noise.value.per_label;
  return input;
}

}  // namespace axzb
