#pragma once
// The threads of the time step's hot stages: a fixed team that each stage wakes, with barriers that spin only
// briefly and then sleep in the kernel. OpenMP's threads spin at every fork, join and barrier for far longer; on
// a machine shared with other work a spinning thread holds a core while the thread it waits for is
// descheduled, and the step, which meets several times per step, runs many times slower on two threads than on
// one. Here a waiting thread gives its core back after a few microseconds.
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace cubepack {

class ThreadTeam {
 public:
  static constexpr int kMaxSize = 256;
  explicit ThreadTeam(int threads);  ///< the caller and threads - 1 workers (at most kMaxSize in all)
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return size_; }

  /// Run job(member) on every member 0 .. size() - 1 (the caller is member 0) and return when all are done.
  template <class Job>
  void run(Job&& job) {
    if (size_ == 1) {
      job(0);
      return;
    }
    job_ = &job;
    call_ = [](void* j, int member) { (*static_cast<Job*>(j))(member); };
    start();
    job(0);
    finish();
  }

  /// Inside a job: wait until every member has reached this barrier.
  void barrier();

 private:
  void start();
  void finish();
  void work(int member);

  int size_;
  void* job_ = nullptr;
  void (*call_)(void*, int) = nullptr;
  std::vector<std::thread> workers_;
  alignas(64) std::atomic<std::uint32_t> generation_{0};  ///< bumped to start a job (or to stop)
  alignas(64) std::atomic<int> done_{0};                  ///< workers done with the current job
  alignas(64) std::atomic<int> arrived_{0};               ///< members at the current barrier
  alignas(64) std::atomic<std::uint32_t> barrier_round_{0};
  bool stopping_ = false;
};

}  // namespace cubepack
