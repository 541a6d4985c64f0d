#include "engine.hpp"

#include <pybind11/pybind11.h>

#include <Kokkos_Core.hpp>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace py = pybind11;

namespace dempy {

namespace {
// The engine of this process: created on first use, never destroyed (its thread is joined by
// shutdown(), registered with atexit by dem/__init__.py). Kokkos is per-process state itself; this
// pointer is the module's only global, guarded by its mutex.
std::mutex g_engine_mutex;
Engine* g_engine = nullptr;
bool g_shut_down = false;

}  // namespace

Engine& Engine::get(int threads) {
  std::lock_guard<std::mutex> g(g_engine_mutex);
  if (g_shut_down) throw std::runtime_error("dem: the engine was shut down (interpreter exit); no new simulations");
  if (!g_engine) {
    g_engine = new Engine(threads);
    std::unique_lock<std::mutex> lk(g_engine->m);
    g_engine->cv.wait(lk, [] { return g_engine->ready_; });
    if (g_engine->init_error_) std::rethrow_exception(g_engine->init_error_);
  } else if (threads > 0 && threads != g_engine->threads_) {
    throw std::runtime_error("dem: this process's engine runs " + std::to_string(g_engine->threads_) +
                             " threads (Kokkos is initialised once per process); threads=" + std::to_string(threads) +
                             " needs a new process (dem.sweep runs each case in its own)");
  }
  return *g_engine;
}

void Engine::shutdown() {
  Engine* e = nullptr;
  {
    std::lock_guard<std::mutex> g(g_engine_mutex);
    e = g_engine;
    g_shut_down = true;
  }
  if (!e || !e->thread_.joinable()) return;
  Session* open = nullptr;
  {
    std::lock_guard<std::mutex> lk(e->m);
    open = e->open;
  }
  if (open) open->close();
  {
    std::lock_guard<std::mutex> lk(e->m);
    e->quit_ = true;
    e->cv.notify_all();
  }
  e->thread_.join();
}

Engine::Engine(int threads) : threads_(threads) { thread_ = std::thread([this] { main(); }); }

void Engine::main() {
  try {
    dem::initKokkos(threads_);
  } catch (...) {
    init_error_ = std::current_exception();
  }
  std::unique_lock<std::mutex> lk(m);
  threads_ = init_error_ ? 0 : int(Kokkos::DefaultHostExecutionSpace::concurrency());
  ready_ = true;
  cv.notify_all();
  if (init_error_) return;
  serveUntil(lk, [this] { return quit_; });
  lk.unlock();
  Kokkos::finalize();
}

void Engine::post(std::function<void()> f) {
  std::lock_guard<std::mutex> lk(m);
  queue_.push_back(std::move(f));
  cv.notify_all();
}

void Engine::call(const std::function<void()>& f) {
  if (onEngineThread()) {
    f();
    return;
  }
  bool done = false;
  std::exception_ptr err;
  post([&] {
    try {
      f();
    } catch (...) {
      err = std::current_exception();
    }
    std::lock_guard<std::mutex> lk(m);
    done = true;
    cv.notify_all();
  });
  std::unique_lock<std::mutex> lk(m);
  cv.wait(lk, [&] { return done; });
  lk.unlock();
  if (err) std::rethrow_exception(err);
}

void Engine::serveUntil(std::unique_lock<std::mutex>& lk, const std::function<bool()>& done) {
  while (!done()) {
    if (!queue_.empty()) {
      std::function<void()> f = std::move(queue_.front());
      queue_.pop_front();
      lk.unlock();
      f();  // tasks catch their own exceptions
      lk.lock();
      continue;
    }
    cv.wait(lk);
  }
}

// ---- Session -------------------------------------------------------------------------------

Session::Session(dem::Scene scene, dem::RunOptions opt, int threads)
    : eng_(Engine::get(threads)), scene_(std::move(scene)), opt_(std::move(opt)) {
  opt_.hook = this;
}

Session::~Session() { close(); }

void Session::start() {
  Session* prev = nullptr;
  {
    std::lock_guard<std::mutex> lk(eng_.m);
    prev = eng_.open;
  }
  if (prev && prev != this) {
    {
      std::lock_guard<std::mutex> lk(eng_.m);
      prev->closed_because_ = "closed when another Simulation was opened (one at a time per process)";
    }
    prev->close();
  }
  {
    std::lock_guard<std::mutex> lk(eng_.m);
    eng_.open = this;
    state_ = State::Starting;
  }
  eng_.post([this] {
    std::exception_ptr err;
    try {
      dem::runScene(scene_, opt_);
    } catch (const Aborted&) {
    } catch (...) {
      err = std::current_exception();
    }
    std::lock_guard<std::mutex> lk(eng_.m);
    driver_done_ = true;
    view_ = nullptr;
    if (err) {
      error_ = err;
      state_ = State::Failed;
    } else if (state_ != State::Closed) {
      if (abort_) state_ = State::Closed;
      else state_ = State::Finished;  // a kind without a hook (impact, probe) ran whole
    }
    if (eng_.open == this) eng_.open = nullptr;
    eng_.cv.notify_all();
  });
  std::unique_lock<std::mutex> lk(eng_.m);
  eng_.cv.wait(lk, [this] { return state_ != State::Starting; });
  if (state_ == State::Failed) {
    const std::exception_ptr e = error_;
    lk.unlock();
    std::rethrow_exception(e);
  }
}

void Session::atStep(const dem::StepView& v, bool finished) {
  std::unique_lock<std::mutex> lk(eng_.m);
  if (abort_) throw Aborted{};
  time_ = v.time();
  step_ = v.step();
  dt_ = v.dt();
  const auto reached = [&] {
    if (finished) return "finished";
    if (state_ == State::Starting) return "started";
    if (interrupt_) return "interrupted";
    if (callback_stop_) return "callback";
    if (step_ >= stop_step_) return "steps";
    if (!std::isnan(until_) && time_ + 0.5 * dt_ >= until_) return "until";
    return "";
  };
  std::string why = reached();
  if (why.empty() && callback_ && every_ > 0 && step_ > run_start_step_ && (step_ - run_start_step_) % every_ == 0) {
    view_ = &v;
    PyObject* cb = callback_;
    PyObject* self = self_;
    lk.unlock();
    bool stop = false;
    std::exception_ptr cb_err;
    {
      py::gil_scoped_acquire gil;
      try {
        const py::object r = py::reinterpret_borrow<py::object>(cb)(py::handle(self));
        stop = PyObject_IsTrue(r.ptr()) == 1;
      } catch (...) {
        cb_err = std::current_exception();  // py::error_already_set: raised by run() on the caller's thread
      }
    }
    lk.lock();
    view_ = nullptr;
    if (cb_err) error_ = cb_err, callback_failed_ = true;
    if (stop || cb_err) callback_stop_ = true;
    if (abort_) throw Aborted{};
    why = reached();
  }
  if (why.empty()) return;
  view_ = &v;
  stop_reason_ = why;
  state_ = finished ? State::Finished : State::Paused;
  go_ = false;
  eng_.cv.notify_all();
  eng_.serveUntil(lk, [this] { return go_ || abort_; });
  view_ = nullptr;
  if (abort_) throw Aborted{};
}

void Session::waitWhileRunning(bool poll_signals) {
  for (;;) {
    {
      std::unique_lock<std::mutex> lk(eng_.m);
      if (eng_.cv.wait_for(lk, std::chrono::milliseconds(50), [this] { return state_ != State::Running; })) return;
    }
    if (poll_signals) {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {  // KeyboardInterrupt now set on this thread: pause, then raise it
        std::lock_guard<std::mutex> lk(eng_.m);
        interrupt_ = true;
        poll_signals = false;
        eng_.cv.notify_all();
      }
    }
  }
}

std::string Session::run(long steps, double until, PyObject* callback, long every, PyObject* self) {
  {
    std::unique_lock<std::mutex> lk(eng_.m);
    if (state_ == State::Failed) {
      const std::exception_ptr e = error_;
      lk.unlock();
      std::rethrow_exception(e);
    }
    if (state_ == State::Closed)
      throw std::runtime_error("dem: this Simulation is closed" + (closed_because_.empty() ? std::string() : ": " + closed_because_));
    if (state_ == State::Finished) return "finished";
    stop_step_ = steps >= 0 ? step_ + steps : std::numeric_limits<long>::max();
    until_ = until;
    if (steps == 0) return "steps";
    if (!std::isnan(until) && time_ + 0.5 * dt_ >= until) return "until";
    callback_ = callback;
    self_ = self;
    every_ = every;
    run_start_step_ = step_;
    callback_stop_ = interrupt_ = callback_failed_ = false;
    state_ = State::Running;
    go_ = true;
    eng_.cv.notify_all();
  }
  bool signalled = false;
  {
    py::gil_scoped_release release;
    waitWhileRunning(true);
  }
  std::unique_lock<std::mutex> lk(eng_.m);
  callback_ = self_ = nullptr;
  signalled = interrupt_;
  const bool cb_failed = callback_failed_;
  const std::exception_ptr e = error_;
  const State st = state_;
  const std::string why = stop_reason_;
  if (cb_failed) error_ = nullptr;  // the run itself is fine: paused, and may continue
  lk.unlock();
  if (signalled) throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
  if (cb_failed || st == State::Failed) std::rethrow_exception(e);
  return why;
}

void Session::close() {
  std::unique_lock<std::mutex> lk(eng_.m);
  if (state_ == State::Starting && !driver_done_ && eng_.open != this) return;  // never started
  if (!driver_done_) {
    abort_ = true;
    eng_.cv.notify_all();
    if (eng_.onEngineThread()) return;  // from a callback: the driver unwinds when it returns
    eng_.cv.wait(lk, [this] { return driver_done_; });
  }
  if (state_ != State::Failed) state_ = State::Closed;
  if (closed_because_.empty()) closed_because_ = "close() was called";
}

template <class F>
auto Session::withView(F&& f) -> decltype(f(std::declval<const dem::StepView&>())) {
  using R = decltype(f(std::declval<const dem::StepView&>()));
  auto check = [&]() -> const dem::StepView* {
    if (view_) return view_;
    if (state_ == State::Closed) throw std::runtime_error("dem: this Simulation is closed: " + closed_because_);
    if (state_ == State::Failed) throw std::runtime_error("dem: this Simulation failed; its state is gone");
    if (state_ == State::Finished)
      throw std::runtime_error("dem: a scene of this kind runs whole and keeps no state to read (impact and probe "
                               "scenes); read its outputs with dem.io.open(out_dir)");
    throw std::runtime_error("dem: the simulation is running; read its state from a callback");
  };
  if (eng_.onEngineThread()) {
    const dem::StepView* v = nullptr;
    {
      std::lock_guard<std::mutex> lk(eng_.m);
      v = check();
    }
    return f(*v);
  }
  {
    std::lock_guard<std::mutex> lk(eng_.m);
    check();
  }
  R r{};
  eng_.call([&] {
    const dem::StepView* v = nullptr;
    {
      std::lock_guard<std::mutex> lk(eng_.m);
      v = check();
    }
    r = f(*v);
  });
  return r;
}

dem::ParticleArrays Session::particles() {
  return withView([](const dem::StepView& v) { return v.particles(); });
}
dem::ContactArrays Session::contacts() {
  return withView([](const dem::StepView& v) { return v.contacts(); });
}
bool Session::hasView() {
  std::lock_guard<std::mutex> lk(eng_.m);
  return view_ != nullptr;
}
Session::State Session::state() {
  std::lock_guard<std::mutex> lk(eng_.m);
  return state_;
}
double Session::time() {
  std::lock_guard<std::mutex> lk(eng_.m);
  return time_;
}
long Session::step() {
  std::lock_guard<std::mutex> lk(eng_.m);
  return step_;
}
double Session::dt() {
  std::lock_guard<std::mutex> lk(eng_.m);
  return dt_;
}

}  // namespace dempy
