#include <mesowall/dpd/threads.h>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>

namespace mesowall::dpd {

namespace {

std::mutex control_mutex;
std::unique_ptr<tbb::global_control> control;
bool initialized = false;

/// MESOWALL_THREADS if set to a positive integer, else 0.
int threads_from_environment() {
  const char* s = std::getenv("MESOWALL_THREADS");
  if (!s || !*s)
    return 0;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  return (end && *end == '\0' && v > 0 && v < 4096) ? static_cast<int>(v) : 0;
}

/// A global limit for n > 0, else none (TBB's default: every core).
void set_locked(int n) {
  if (n <= 0)
    n = threads_from_environment();
  control.reset();
  if (n > 0)
    control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(n));
  initialized = true;
}

} // namespace

void set_threads(int n) {
  std::lock_guard<std::mutex> lock(control_mutex);
  set_locked(n);
}

int threads() {
  {
    std::lock_guard<std::mutex> lock(control_mutex);
    if (!initialized)
      set_locked(0);
  }
  return static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

void run_with_threads(int n, const std::function<void()>& body) {
  if (n <= 0) {
    body();
    return;
  }
  tbb::task_arena arena(n);
  arena.execute(body);
}

void parallel_for_each(std::size_t n, const std::function<void(std::size_t)>& body) {
  if (n == 0)
    return;
  if (n == 1 || threads() == 1) {
    for (std::size_t i = 0; i < n; ++i)
      body(i);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                        body(i);
                    });
}

void parallel_chunks(std::size_t n, std::size_t chunk,
                     const std::function<void(std::size_t, std::size_t)>& body) {
  if (n <= chunk || chunk == 0) {
    body(0, n);
    return;
  }
  parallel_for_each((n + chunk - 1) / chunk,
                    [&](std::size_t k) { body(k * chunk, std::min(n, (k + 1) * chunk)); });
}

} // namespace mesowall::dpd
