#pragma once
// f(0) .. f(count - 1) on the machine's cores (the planner's materials are
// independent of each other). Every index runs; the exception of the lowest
// index that threw is rethrown, so that the error does not depend on the
// threads' timing.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

#include "tables.hpp"

namespace lobefx {

template <class F>
void parallel_for(std::size_t count, F&& f) {
  const std::size_t threads = std::min<std::size_t>(count, std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < count;) try {
        f(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t)
    pool.emplace_back([&] {
      work();
      release_thread_mpfr_caches();
    });
  work();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace lobefx
