// The calling thread's CPU time, beside the wall clock (Stopwatch, deadline.hpp): unlike the
// wall clock it does not count the time other processes hold the core, so timings taken on a
// shared machine stay comparable. Used by the planner's stage timing, the flight's frame and
// replan timing, and the benchmarks.
#pragma once

namespace poiplan {

/// CPU time the calling thread has used [ms] (CLOCK_THREAD_CPUTIME_ID).
double threadCpuMs();

}  // namespace poiplan
