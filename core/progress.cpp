#include "core/progress.h"

#include <cstdio>

namespace kitchenmap {
namespace {
std::atomic<bool> g_enabled{false};
constexpr auto kPrintInterval = std::chrono::milliseconds(500);
}  // namespace

void setProgressEnabled(bool enabled) { g_enabled = enabled; }

Progress::Progress(std::string stage, std::size_t total)
    : stage_(std::move(stage)), total_(total), start_(std::chrono::steady_clock::now()), last_print_(start_) {}

Progress::~Progress() { finish(); }

double Progress::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::advance(std::size_t steps) {
  const std::size_t done = done_ += steps;
  if (!g_enabled) return;
  std::unique_lock<std::mutex> lock(print_mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_print_ < kPrintInterval) return;
  last_print_ = now;
  printed_ = true;
  print(done);
}

void Progress::print(std::size_t done) {
  const double percent = total_ ? 100.0 * double(done) / double(total_) : 100.0;
  std::fprintf(stderr, "[%s] %3.0f%%  %.1f s\n", stage_.c_str(), percent > 100 ? 100 : percent, elapsedSeconds());
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(print_mutex_);
  if (finished_) return;
  finished_ = true;
  // Work that took under a second and showed no progress needs no closing line either.
  if (g_enabled && (printed_ || elapsedSeconds() >= 1.0))
    std::fprintf(stderr, "[%s] done in %.2f s\n", stage_.c_str(), elapsedSeconds());
}

}  // namespace kitchenmap
