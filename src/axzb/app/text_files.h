// Whole text files in and out, for every format of the app layer: "-" is
// standard input or output. Errors are kInvalidInput with one line naming
// the file ("cannot read 'x.json': No such file or directory").
#ifndef AXZB_APP_TEXT_FILES_H_
#define AXZB_APP_TEXT_FILES_H_

#include <cstddef>
#include <string>

#include "axzb/core/status.h"

namespace axzb {

// Reads a whole file, or standard input for "-".
StatusOr<std::string> ReadTextFile(const std::string& path);

// Writes `text` to a file, or standard output for "-".
Check WriteTextFile(const std::string& path, const std::string& text);

// The largest text file the data set readers accept.
constexpr size_t kMaxDatasetFileBytes = size_t{64} << 20;

// ReadTextFile for the files of a data set: refuses a directory, a FIFO or
// device (which could block or never end) and a file over
// kMaxDatasetFileBytes, naming the path.
StatusOr<std::string> ReadDatasetFile(const std::string& path);

}  // namespace axzb

#endif  // AXZB_APP_TEXT_FILES_H_
