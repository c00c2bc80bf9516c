#include "mujoco_errors.hpp"

#include <mujoco/mujoco.h>

namespace tableclear::sim::detail {
namespace {

thread_local std::vector<std::string> t_warnings;

void onError(const char* message) {
  // MuJoCo's C code is compiled with unwind tables on this platform (x86-64 default), so the
  // exception propagates through it to the World call that triggered it.
  throw MujocoError(std::string("MuJoCo error: ") + (message ? message : "(no message)"));
}

void onWarning(const char* message) {
  if (t_warnings.size() < 100) t_warnings.emplace_back(message ? message : "(no message)");
}

}  // namespace

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = onError;
    mju_user_warning = onWarning;
  });
}

std::vector<std::string> takeMujocoWarnings() {
  std::vector<std::string> out;
  out.swap(t_warnings);
  return out;
}

std::mutex& mujocoLoadMutex() {
  static std::mutex m;
  return m;
}

}  // namespace tableclear::sim::detail
