#pragma once
// A fixed set of worker threads that run one job over [0, count) in
// contiguous chunks, the calling thread taking the first. BatchEnv steps its
// environments through it with the GIL released; with one thread it calls the
// job directly and starts nothing.
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace swarm::python {

class StepPool {
 public:
  explicit StepPool(int threads) {
    for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { work(w); });
  }
  ~StepPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& worker : workers_) worker.join();
  }
  StepPool(const StepPool&) = delete;
  StepPool& operator=(const StepPool&) = delete;

  // Calls job(begin, end) on disjoint chunks covering [0, count) and returns
  // when all are done; rethrows the first exception a chunk threw.
  void run(int count, const std::function<void(int, int)>& job) {
    if (workers_.empty()) {
      job(0, count);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      count_ = count;
      pending_ = static_cast<int>(workers_.size());
      failure_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    run_chunk(0, job);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  void run_chunk(int index, const std::function<void(int, int)>& job) {
    const int begin = static_cast<int>(static_cast<long long>(count_) * index / threads());
    const int end = static_cast<int>(static_cast<long long>(count_) * (index + 1) / threads());
    try {
      if (begin < end) job(begin, end);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
    }
  }

  void work(int index) {
    unsigned long long seen = 0;
    for (;;) {
      const std::function<void(int, int)>* job = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_) return;
        seen = generation_;
        job = job_;
      }
      run_chunk(index, *job);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (--pending_ == 0) done_.notify_one();
      }
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(int, int)>* job_ = nullptr;
  int count_ = 0;
  int pending_ = 0;
  unsigned long long generation_ = 0;
  bool stopping_ = false;
  std::exception_ptr failure_;
};

}  // namespace swarm::python
