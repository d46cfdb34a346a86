// Work split across threads. Each parallel stage (the all-pairs nearest-neighbour searches, the
// descents of the maps along the edges, the sparse products of LOBPCG) hands contiguous ranges of
// its items to parallel_for, and the detection its candidates' refinements to parallel_tasks;
// every item is computed exactly as on one thread, so the results do not depend on the threads.
#pragma once

#include <atomic>
#include <functional>

namespace gisym {

// The most threads parallel_for uses when called from this thread: the innermost ThreadLimit's
// (0 there, or none set: one per core of this machine, std::thread::hardware_concurrency()).
int thread_limit();

// Sets this thread's limit for the object's lifetime (Detector::run: DetectOptions::threads).
class ThreadLimit {
 public:
  explicit ThreadLimit(int threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  int previous_;
};

// A caller's request to stop a run early (Python's Ctrl-C, say): while a StopScope is alive on
// this thread, parallel_for, parallel_tasks and stop_point() throw gisym::Error
// (ErrorKind::Interrupted) once *flag is true, on this thread and on the threads they start.
class StopScope {
 public:
  explicit StopScope(const std::atomic<bool>* flag);
  ~StopScope();
  StopScope(const StopScope&) = delete;
  StopScope& operator=(const StopScope&) = delete;

 private:
  const std::atomic<bool>* previous_;
};
// Throws as above when the innermost StopScope's flag is set; for long loops that call neither.
void stop_point();

// Calls body(begin, end) on contiguous ranges that cover [0, count) once each: one range per
// thread, on at most thread_limit() threads, each range at least min_count items long (so one
// thread only when count < 2 min_count). The calling thread takes the first range; a
// parallel_for within body runs on body's thread. Returns when every range is done; an
// exception thrown by body is rethrown here (the first range's first).
void parallel_for(long count, long min_count, const std::function<void(long begin, long end)>& body);

// Calls task(i) once for each i in [0, count), on at most thread_limit() threads, each thread
// taking the next index when done with its last (for tasks of uneven cost). Otherwise as
// parallel_for: a parallel_for within a task runs on its thread; the first exception (by index) is
// rethrown.
void parallel_tasks(long count, const std::function<void(long index)>& task);

}  // namespace gisym
