#include "thread_team.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace cubepack {

namespace {

// About 20-50 microseconds of spinning before sleeping: longer than a balanced stage keeps a member waiting
// on an idle machine, far shorter than a time slice of another process.
constexpr int kSpins = 2000;

inline void pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

// Wait until `word` differs from `seen`: spin, then sleep (C++20 atomic wait: a futex on Linux).
template <class T>
void awaitChange(const std::atomic<T>& word, T seen) {
  for (int i = 0; i < kSpins; ++i) {
    if (word.load(std::memory_order_acquire) != seen) return;
    pause();
  }
  while (word.load(std::memory_order_acquire) == seen) word.wait(seen, std::memory_order_acquire);
}

}  // namespace

ThreadTeam::ThreadTeam(int threads) : size_(threads < 1 ? 1 : threads > kMaxSize ? kMaxSize : threads) {
  workers_.reserve(size_ - 1);
  for (int member = 1; member < size_; ++member) workers_.emplace_back([this, member] { work(member); });
}

ThreadTeam::~ThreadTeam() {
  stopping_ = true;
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadTeam::start() {
  done_.store(0, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
}

void ThreadTeam::finish() {
  for (int i = 0; i < kSpins; ++i) {
    if (done_.load(std::memory_order_acquire) == size_ - 1) return;
    pause();
  }
  for (int seen = done_.load(std::memory_order_acquire); seen != size_ - 1; seen = done_.load(std::memory_order_acquire))
    done_.wait(seen, std::memory_order_acquire);
}

void ThreadTeam::work(int member) {
  // The generation the team was made with, not the current one: a worker that starts late must still take
  // the first job, which may already have been announced.
  std::uint32_t seen = 0;
  for (;;) {
    awaitChange(generation_, seen);
    seen = generation_.load(std::memory_order_acquire);
    if (stopping_) return;
    call_(job_, member);
    done_.fetch_add(1, std::memory_order_acq_rel);
    done_.notify_one();
  }
}

void ThreadTeam::barrier() {
  if (size_ == 1) return;
  const std::uint32_t round = barrier_round_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) == size_ - 1) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_round_.fetch_add(1, std::memory_order_release);
    barrier_round_.notify_all();
    return;
  }
  awaitChange(barrier_round_, round);
}

}  // namespace cubepack
