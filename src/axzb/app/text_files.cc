#include "axzb/app/text_files.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <system_error>

#include "axzb/app/internal/text.h"

namespace axzb {

namespace fs = std::filesystem;
using internal::InvalidInput;

StatusOr<std::string> ReadTextFile(const std::string& path) {
  if (path == "-") {
    return std::string(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return InvalidInput("cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) return InvalidInput("cannot read '" + path + "': read error");
  return s.str();
}

Check WriteTextFile(const std::string& path, const std::string& text) {
  if (path == "-") {
    std::cout << text;
    std::cout.flush();
    return std::cout ? Check::Ok() : InvalidInput("cannot write to standard output");
  }
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) return InvalidInput("cannot write '" + path + "': " + std::strerror(errno));
  return Check::Ok();
}

StatusOr<std::string> ReadDatasetFile(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!ec && fs::is_directory(status)) return InvalidInput("'" + path + "' is a directory");
  if (!ec && fs::exists(status) && !fs::is_regular_file(status) && path != "-") {
    return InvalidInput("'" + path + "' is not a regular file");
  }
  if (!ec && fs::is_regular_file(status)) {
    const uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxDatasetFileBytes) {
      return InvalidInput("'" + path + "' is " + std::to_string(size) + " bytes, more than the " +
                          std::to_string(kMaxDatasetFileBytes) + " a data set file may have");
    }
  }
  StatusOr<std::string> text = ReadTextFile(path);
  if (text.ok() && text.value.size() > kMaxDatasetFileBytes) {
    return InvalidInput("'" + path + "' is larger than the " + std::to_string(kMaxDatasetFileBytes) +
                        " bytes a data set file may have");
  }
  return text;
}

}  // namespace axzb
