#pragma once
// The ping side of a ping-pong benchmark, shared by our transport's and the
// raw Fast DDS one so both measure the same thing: the next ping is sent from
// the handler that receives the answer to the last one (as Cyclone's ddsperf
// does), so a round trip contains no hand-off to a waiting thread.

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <vector>

namespace smcpc::bench {

class PingChain {
 public:
  using Clock = std::chrono::steady_clock;

  /// `send(i)` publishes ping i; `count` round trips after `warmup` ones.
  PingChain(std::function<void(long)> send, int count, int warmup = 200)
      : send_(std::move(send)), count_(count), warmup_(warmup) {
    rtt_.reserve(static_cast<std::size_t>(count));
  }

  /// Sends the first ping and waits until the last answer, or until no
  /// answer came for `stall`. Returns false on a stall.
  bool run(std::chrono::milliseconds stall) {
    {
      std::lock_guard<std::mutex> lock(m_);
      sent_at_ = Clock::now();
      progress_ = sent_at_;
    }
    send_(0);
    std::unique_lock<std::mutex> lock(m_);
    while (next_ < warmup_ + count_) {
      if (cv_.wait_until(lock, progress_ + stall) == std::cv_status::timeout &&
          Clock::now() - progress_ >= stall) {
        std::fprintf(stderr, "ping: no answer to ping %ld within %lld ms\n", next_,
                     static_cast<long long>(stall.count()));
        return false;
      }
    }
    return true;
  }

  /// Called from the answer handler with the step it echoes.
  void on_answer(long step) {
    long send_next = -1;
    {
      std::lock_guard<std::mutex> lock(m_);
      if (step != next_) return;  // not the answer awaited (a stale one)
      const auto now = Clock::now();
      if (next_ >= warmup_)
        rtt_.push_back(std::chrono::duration<double, std::micro>(now - sent_at_).count());
      progress_ = now;
      ++next_;
      if (next_ < warmup_ + count_) {
        send_next = next_;
        sent_at_ = Clock::now();
      }
    }
    if (send_next >= 0) {
      send_(send_next);
    } else {
      cv_.notify_one();
    }
  }

  /// "rtt_median_us=... rtt_p99_us=... samples=..." (after a successful run).
  void print() {
    std::sort(rtt_.begin(), rtt_.end());
    std::printf("rtt_median_us=%.1f rtt_p99_us=%.1f samples=%zu\n", rtt_[rtt_.size() / 2],
                rtt_[std::min(rtt_.size() - 1, rtt_.size() * 99 / 100)], rtt_.size());
  }

 private:
  std::function<void(long)> send_;
  int count_, warmup_;
  std::mutex m_;
  std::condition_variable cv_;
  long next_ = 0;  // the ping whose answer is awaited
  Clock::time_point sent_at_, progress_;
  std::vector<double> rtt_;
};

}  // namespace smcpc::bench
