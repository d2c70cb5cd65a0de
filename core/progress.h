#pragma once
// Progress of long work on stderr: "[stage]  42%  1.3 s", at most twice a second, and a final
// "[stage] done in 2.1 s" for work that took a second or more. Off unless enabled (the command
// line enables it unless --quiet).
#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace kitchenmap {

void setProgressEnabled(bool enabled);

class Progress {
 public:
  Progress(std::string stage, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Thread-safe: counts `steps` more units of work done.
  void advance(std::size_t steps = 1);
  // Prints the final line (also done by the destructor when not called).
  void finish();
  double elapsedSeconds() const;

 private:
  void print(std::size_t done);

  std::string stage_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  std::mutex print_mutex_;
  bool finished_ = false;
  bool printed_ = false;
};

}  // namespace kitchenmap
