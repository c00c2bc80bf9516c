#pragma once

/// The project's one thread pool: parallelFor runs independent jobs — push rollouts, experiment
/// runs, benchmark scenes — on a few threads. Each job writes its result into a slot of its own
/// index, so results do not depend on which thread ran which job.

#include <cstddef>
#include <functional>

namespace tableclear {

/// `threads` when it is > 0, else the hardware's concurrency (at least 1).
int resolveThreads(int threads);

/// Runs fn(i) for every i in [0, count) on min(resolveThreads(threads), count) threads, the
/// calling thread among them, each taking the next index from a shared counter. When a job
/// throws, no further index is started; the jobs running finish, and the exception of the lowest
/// index that threw is rethrown here. Indices are handed out in order, so every lower index ran:
/// it is the exception a serial loop would have stopped at, whatever the threads' timing.
void parallelFor(std::size_t count, int threads, const std::function<void(std::size_t)>& fn);

}  // namespace tableclear
