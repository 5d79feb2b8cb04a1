// How a long library call runs: worker threads, progress reports, cancellation. One context is passed
// to EvaluateQuality, Rank, Refine, Plan, Sweep and Tradeoff instead of settings scattered over their
// options, so an embedding program (a ROS node, the Python module) controls all of them in one place.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {

// Thrown by a long call whose ExecutionContext::cancel read true; its partial results are discarded.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

// The most worker threads (the one documented range of every --threads): more only oversubscribe.
inline constexpr int kMaxThreads = 256;

struct ExecutionContext {
  int threads = 0;  // worker threads, 1..kMaxThreads; 0 = all the hardware offers
  // Optional: (stage, work done, work in all), called on the calling thread, one call at a time.
  std::function<void(std::string_view stage, std::int64_t done, std::int64_t total)> progress{};
  // Optional: polled between samples (EvaluateQuality) and after every batch (Rank), so at least every
  // ~0.1 s of work; once it reads true the call stops and throws Cancelled.
  const std::atomic<bool>* cancel = nullptr;

  // The invalid field and its valid range; empty if valid.
  FieldError Validate() const {
    if (threads < 0 || threads > kMaxThreads)
      return {"threads", "must be an integer from 1 to " + std::to_string(kMaxThreads) + " (or 0 for all cores), got " +
                             std::to_string(threads)};
    return {};
  }
  // Whether the caller asked to stop (cheap: call it as often as every sample).
  bool Cancelling() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
};

}  // namespace pushgrasp
