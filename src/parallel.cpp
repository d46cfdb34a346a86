#include "gisym/parallel.h"

#include "gisym/error.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace gisym {
namespace {
thread_local int current_limit = 0;
thread_local const std::atomic<bool>* current_stop = nullptr;
}

int thread_limit() {
  if (current_limit > 0) return current_limit;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadLimit::ThreadLimit(int threads) : previous_(current_limit) { current_limit = std::max(threads, 0); }
ThreadLimit::~ThreadLimit() { current_limit = previous_; }

StopScope::StopScope(const std::atomic<bool>* flag) : previous_(current_stop) { current_stop = flag; }
StopScope::~StopScope() { current_stop = previous_; }

void stop_point() {
  if (current_stop && current_stop->load(std::memory_order_relaxed))
    throw Error(ErrorKind::Interrupted, "interrupted");
}

void parallel_for(long count, long min_count, const std::function<void(long, long)>& body) {
  stop_point();
  if (count <= 0) return;
  const long threads = std::max(1L, std::min<long>(thread_limit(), count / std::max(min_count, 1L)));
  if (threads == 1) return body(0, count);
  std::vector<std::exception_ptr> errors(static_cast<size_t>(threads));
  const std::atomic<bool>* stop = current_stop;
  const auto range = [&](long t) {
    try {
      const ThreadLimit serial(1);  // parallel_for within body: on its thread
      const StopScope stop_of_caller(stop);
      body(count * t / threads, count * (t + 1) / threads);
    } catch (...) {
      errors[static_cast<size_t>(t)] = std::current_exception();
    }
  };
  // A thread that cannot be started (std::system_error) leaves its range, and the later ones,
  // to the calling thread: joinable threads must not be left behind by an exception.
  std::vector<std::thread> others;
  others.reserve(static_cast<size_t>(threads - 1));
  long started = 1;
  try {
    for (; started < threads; ++started) others.emplace_back(range, started);
  } catch (const std::system_error&) {
  }
  range(0);
  for (long t = started; t < threads; ++t) range(t);
  for (auto& t : others) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

void parallel_tasks(long count, const std::function<void(long)>& task) {
  if (count <= 0) return;
  std::vector<std::exception_ptr> errors(static_cast<size_t>(count));
  std::atomic<long> next{0};
  parallel_for(std::min<long>(thread_limit(), count), 1, [&](long, long) {
    for (long i = next++; i < count; i = next++) {
      try {
        stop_point();
        task(i);
      } catch (...) {
        errors[static_cast<size_t>(i)] = std::current_exception();
      }
    }
  });
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace gisym
