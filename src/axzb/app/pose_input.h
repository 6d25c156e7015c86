// The input of `axzb calibrate` from a path: a pose JSON file (or "-",
// standard input; app/pose_json.h), or a folder of tag_T_cam_C_{A,B}.csv
// files (app/pose_csv_folder.h). Which one a path is is decided here, once,
// for the CLI and the bindings.
#ifndef AXZB_APP_POSE_INPUT_H_
#define AXZB_APP_POSE_INPUT_H_

#include <string>

#include "axzb/app/pose_json.h"
#include "axzb/core/status.h"

namespace axzb {

// A folder: ReadPoseCsvFolder (labelled). Anything else: the text of the
// file (ReadTextFile; "-" is standard input) through ParsePoseInputJson,
// its messages prefixed with the path ("data.json: pairs[3].x: ...").
StatusOr<PoseInput> ReadPoseInput(const std::string& path);

// `input` with its noise model replaced by `noise_json`, a "noise" object
// of the pose JSON ({"A": level, "B": level, "per_label": {...}}, as
// ParseLabelledNoiseJson reads it): what `calibrate --noise-model` gives,
// for instance to a CSV folder, which carries none. "per_label" needs
// labelled input.
StatusOr<PoseInput> WithNoiseModel(PoseInput input, const std::string& noise_json);

}  // namespace axzb

#endif  // AXZB_APP_POSE_INPUT_H_
