// kaiten's own thread pool: the rasterizer's stages and the comparison's bands run on it, so
// no library's pool (OpenImageIO's, until issue 20) has to be loaded to draw or compare.
//
//   parallel_for(n, threads, f)   f(i) for every i in [0, n), on up to `threads` threads
//                                 (0: one per core), the calling thread among them
//
// The workers live for the process and are started when first needed, up to the most any
// call has asked for. Indexes are taken in increasing order, a few at a time (an eighth of a
// thread's share), by whichever thread is free, so the work a call does may not depend on which thread runs an index (kaiten's
// stages write each index's result to its own place, and merge in index order). A call made
// from inside another (a stage inside a frame worker) is safe: the caller works on its own
// indexes until none is left, so it never waits on a thread that waits on it. The first
// exception an index throws is rethrown by the call once every index it started has ended.
// A worker that cannot be started (a thread limit, a memory limit) is done without: the
// call runs on the threads there are, the caller at least.
#pragma once

#include <cstdint>
#include <functional>

namespace kaiten {

void parallel_for(std::int64_t n, int threads, const std::function<void(std::int64_t)>& f);

// The threads `threads` means: itself if positive, else one per core (at least 1).
int thread_count(int threads);

}  // namespace kaiten
