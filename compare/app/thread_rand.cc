/// @file thread_rand.cc
/// @brief The C library's rand() and srand() with one sequence per thread, for this program.
///
/// Debian's METIS 5 (the ordering of the DPD's UMFPACK and CHOLMOD and of the FE's MUMPS) seeds
/// srand() at each call and then draws rand(); Trilinos' Epetra draws rand() whenever it makes a
/// vector. glibc keeps ONE sequence per process, so a DPD ordering beside an FE solve on another
/// thread (verify runs them side by side) drew numbers in an order set by the timing and its
/// results changed in the last digits from run to run. Defined here, in the program, these two
/// take the place of glibc's for every library the program loads (the dynamic linker looks in
/// the program first; CMakeLists exports them): each thread draws glibc's own TYPE_3 sequence
/// (random_r, 128-byte state, seed 1 until srand), so a single-threaded run draws exactly the
/// numbers it drew before, and a thread's draws no longer depend on the other threads.

#include <stdlib.h>

namespace {

/// One thread's generator: glibc's default state (initstate with 128 bytes), seed 1.
struct ThreadGenerator {
  char state[128] = {};
  random_data data = {};
  ThreadGenerator() { initstate_r(1, state, sizeof state, &data); }
};

ThreadGenerator& generator() {
  thread_local ThreadGenerator g;
  return g;
}

} // namespace

extern "C" {

int rand(void) noexcept {
  int32_t r = 0;
  random_r(&generator().data, &r);
  return r;
}

void srand(unsigned int seed) noexcept {
  srandom_r(seed, &generator().data);
}

} // extern "C"
