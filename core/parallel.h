// TaskRunner: how World spreads independent pieces of one step over threads without
// starting any itself (the caller owns the workers and hands them in).
//
// run(tasks, f) calls f(0), ..., f(tasks - 1), each exactly once, in any order and on
// any of the runner's threads, and returns when all have returned. The tasks must be
// independent (each writes only its own slots) and must not throw. A result that is
// assembled from the tasks' slots in task order is then the same bits whatever the
// runner, which is what keeps a run's result independent of its thread count.
//
// Thread safety: one run() at a time per runner.
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

namespace icedem {

// A non-owning reference to a callable void(size_t): no allocation, unlike
// std::function, so that a step stays allocation-free. The callable must outlive it.
class TaskFunction {
 public:
  // A lambda written in the call, run(n, [&](size_t t) { ... }), lives until run()
  // returns, which is as long as the reference is used.
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, TaskFunction>>>
  TaskFunction(F&& f)  // NOLINT(google-explicit-constructor): a reference, like a span
      : object_(const_cast<void*>(static_cast<const void*>(&f))),
        call_([](void* o, size_t t) { (*static_cast<std::remove_reference_t<F>*>(o))(t); }) {}
  void operator()(size_t task) const { call_(object_, task); }

 private:
  void* object_;
  void (*call_)(void*, size_t);
};

class TaskRunner {
 public:
  virtual ~TaskRunner() = default;
  // How many threads run tasks at once (1 for the serial runner): callers size their
  // chunks by it, never their results.
  virtual size_t concurrency() const = 0;
  // The most threads it may ever run tasks on (concurrency() may be fewer at times: a
  // pool sharing the machine's cores with other jobs).
  virtual size_t capacity() const { return concurrency(); }
  virtual void run(size_t tasks, TaskFunction f) = 0;
};

// Runs the tasks one after the other on the calling thread, in task order.
class SerialTaskRunner final : public TaskRunner {
 public:
  size_t concurrency() const override { return 1; }
  void run(size_t tasks, TaskFunction f) override {
    for (size_t t = 0; t < tasks; ++t) f(t);
  }
};

}  // namespace icedem
