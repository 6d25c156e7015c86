#include "axzb/solvers/result.h"


namespace axzb {

CalibrationResult Failure(Status status, std::string message) {
  CalibrationResult result;
  result.status = status;
  result.message = std::move(message);
  return result;
}

}  // namespace axzb
