#pragma once
/// \file mujoco_errors.hpp
/// (internal) MuJoCo reports fatal errors through a global callback that by default prints and
/// exits the process; a long-running robot process must not die on bad input, so the callback
/// installed here throws MujocoError instead. Warnings are collected per thread.

#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace tableclear::sim::detail {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs the callbacks (once per process; later calls do nothing).
void installMujocoHandlers();

/// Warnings MuJoCo issued on this thread since the last call.
std::vector<std::string> takeMujocoWarnings();

/// mj_loadXML keeps global state (the last parsed model) in MuJoCo 2.2.2: serialise it.
std::mutex& mujocoLoadMutex();

}  // namespace tableclear::sim::detail
