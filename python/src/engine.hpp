// The Python module's engine thread and simulation sessions (host only).
//
// Why a thread: Kokkos' OpenMP backend may only launch work from the thread that initialised it
// (Kokkos 3.4: a thread-local instance pointer), and a Python Simulation is paused and resumed
// from whichever thread calls it. So one engine thread per process initialises Kokkos, runs every
// scene driver and every read of a simulation's state; Python threads post work to it and wait
// (with the GIL released). A paused simulation is a driver blocked in its step hook
// (src/step_hook.hpp) serving the engine's queue, so state reads run while it waits.
//
// One open simulation at a time: a driver paused in its hook owns the engine thread. Opening a
// second closes the first (documented in python/README.md).
#pragma once
#include <Python.h>

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "run.hpp"
#include "scene.hpp"
#include "step_hook.hpp"

namespace dempy {

/// Thrown from the hook to abandon a paused run (not a std::exception: nothing in the drivers catches it).
struct Aborted {};

class Session;

class Engine {
 public:
  /// The process's engine, started on first use with `threads` Kokkos threads (0: Kokkos' default,
  /// OMP_NUM_THREADS or all cores). A later call asking for another count throws.
  static Engine& get(int threads);
  /// Close the open session, finalise Kokkos and join the thread (atexit; idempotent).
  static void shutdown();

  /// Run f on the engine thread and wait for it; its exception is rethrown here. Call without the GIL.
  void call(const std::function<void()>& f);
  /// Queue f on the engine thread without waiting.
  void post(std::function<void()> f);
  /// On the engine thread, with `lk` held: run queued work until done() holds.
  void serveUntil(std::unique_lock<std::mutex>& lk, const std::function<bool()>& done);
  bool onEngineThread() const { return std::this_thread::get_id() == thread_.get_id(); }
  int threads() const { return threads_; }

  std::mutex m;
  std::condition_variable cv;
  Session* open = nullptr;  ///< the session whose driver holds the engine (guarded by m)

 private:
  explicit Engine(int threads);
  void main();
  std::thread thread_;
  std::deque<std::function<void()>> queue_;
  bool quit_ = false;
  int threads_;
  bool ready_ = false;
  std::exception_ptr init_error_;
};

/// One run of a scene: the driver on the engine thread, paused between steps on request.
class Session final : public dem::StepHook {
 public:
  enum class State { Starting, Running, Paused, Finished, Failed, Closed };

  Session(dem::Scene scene, dem::RunOptions opt, int threads);
  ~Session() override;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Start the driver and wait (GIL released) until it pauses before its first step or ends.
  void start();
  /// Continue until `steps` more steps (< 0: no limit) or simulated time `until` (NaN: none), the
  /// callback (every `every` steps, holding the GIL) returns true, Ctrl-C, or the end. Returns why
  /// it stopped: "steps", "until", "callback", "finished". Call with the GIL held; releases it.
  std::string run(long steps, double until, PyObject* callback, long every, PyObject* self);
  /// Abandon the run (the driver unwinds; outputs written so far stay). Idempotent.
  void close();

  /// Read the paused state (on the engine thread; directly from inside a callback).
  dem::ParticleArrays particles();
  dem::ContactArrays contacts();
  State state();
  double time();
  long step();
  double dt();
  bool hasView();  ///< kinds without a hook (impact, probe) never pause: no state to read
  const dem::Scene& scene() const { return scene_; }
  const dem::RunOptions& options() const { return opt_; }

  void atStep(const dem::StepView& view, bool finished) override;

 private:
  template <class F>
  auto withView(F&& f) -> decltype(f(std::declval<const dem::StepView&>()));
  void waitWhileRunning(bool poll_signals);

  Engine& eng_;
  dem::Scene scene_;
  dem::RunOptions opt_;
  // guarded by eng_.m:
  State state_ = State::Starting;
  bool go_ = false, abort_ = false, interrupt_ = false, driver_done_ = false;
  const dem::StepView* view_ = nullptr;
  long stop_step_ = std::numeric_limits<long>::max();
  double until_ = std::numeric_limits<double>::quiet_NaN();
  long every_ = 0, run_start_step_ = 0;
  PyObject* callback_ = nullptr;  ///< borrowed for the duration of run()
  PyObject* self_ = nullptr;
  bool callback_stop_ = false;
  bool callback_failed_ = false;
  std::string closed_because_;
  std::string stop_reason_;  ///< why the driver last paused: "started", "steps", "until", ...
  double time_ = 0, dt_ = 0;
  long step_ = 0;
  std::exception_ptr error_;
  friend class Engine;
};

}  // namespace dempy
