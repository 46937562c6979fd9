// Internal, header-only: the one way the library runs work on several
// threads. The caller splits the work into parts; RunParts runs part 0 on
// the calling thread and the others on new threads, and it never lets a
// thread problem end the process:
// - a thread that cannot be started (std::system_error: the system is out
//   of threads or memory) leaves its part to the calling thread, so the
//   result is the same, only slower;
// - an exception thrown by a part on any thread is caught there and
//   rethrown on the calling thread once every thread has joined (a thread
//   that ends with an exception would call std::terminate), where the
//   public API's guard (format/api_guard.h) turns it into a Status.
#ifndef CSRBF_FORMAT_PARALLEL_H_
#define CSRBF_FORMAT_PARALLEL_H_

#include <exception>
#include <thread>
#include <vector>

namespace csrbf {

// Calls fn(part) for part = 0 .. parts - 1 (parts <= 1: fn(0) on this
// thread). The parts must be independent.
template <typename Fn>
void RunParts(int parts, Fn&& fn) {
  if (parts <= 1) {
    fn(0);
    return;
  }
  std::vector<std::exception_ptr> errors(static_cast<size_t>(parts));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(parts - 1));  // no reallocation below
  int started = 1;
  for (; started < parts; ++started) {
    const int k = started;
    try {
      pool.emplace_back([&fn, &errors, k] {
        try {
          fn(k);
        } catch (...) {
          errors[static_cast<size_t>(k)] = std::current_exception();
        }
      });
    } catch (...) {
      break;  // parts started .. parts - 1 run here
    }
  }
  try {
    fn(0);
    for (int k = started; k < parts; ++k) fn(k);
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace csrbf

#endif  // CSRBF_FORMAT_PARALLEL_H_
