#include "failure.hpp"

#include "coupling/errors.hpp"
#include "coupling/models.hpp"
#include "fluid/solver.hpp"
#include "fluid_model.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace thinfsi::fluid_parallel {
namespace coupling = thinfsi::coupling;

Failure failure_of(std::exception_ptr error) {
  Failure f{int(coupling::ErrorCode::model_failure), "", 0};
  try {
    std::rethrow_exception(error);
  } catch (const thinfsi::fluid::NonPhysicalElsewhere& e) {
    f.message = e.what(), f.precedence = Failure::kEcho;
  } catch (const thinfsi::fluid_service::StepRefused& e) {
    f.code = int(e.code()), f.message = e.info().message;
    f.precedence = std::clamp(e.stage(), 1, Failure::kEcho - 1);
  } catch (const coupling::PressureRequestError& e) {
    f.code = int(e.code()), f.message = e.info().message, f.pressure_request = true;
  } catch (const coupling::CouplingError& e) {
    f.code = int(e.code()), f.message = e.info().message;
  } catch (const std::exception& e) {
    f.message = e.what();
  } catch (...) {
    f.message = "an unknown exception";
  }
  return f;
}

std::string packed(const Failure& failure) {
  const std::int32_t head[2] = {failure.code, failure.pressure_request ? 1 : 0};
  std::string bytes(sizeof head, '\0');
  std::memcpy(bytes.data(), head, sizeof head);
  return bytes + failure.message;
}

Failure unpacked(const std::string& bytes) {
  Failure f;
  std::int32_t head[2] = {0, 0};
  if (bytes.size() < sizeof head) return f;
  std::memcpy(head, bytes.data(), sizeof head);
  f.code = head[0], f.pressure_request = head[1] != 0, f.message = bytes.substr(sizeof head);
  return f;
}

int failure_key(const Failure* failure, int rank, int size) {
  return failure ? failure->precedence * size + rank : kNoFailureAt * size;
}

void report(const Failure& failure, int rank, int size, std::exception_ptr own) {
  if (rank == 0) std::rethrow_exception(own);
  const std::string message =
      "fluid rank " + std::to_string(rank) + " of " + std::to_string(size) + ": " + failure.message;
  if (failure.pressure_request)
    throw coupling::PressureRequestError(coupling::ErrorCode(failure.code), message);
  throw coupling::ModelError(coupling::ErrorCode(failure.code), message);
}

}  // namespace thinfsi::fluid_parallel
