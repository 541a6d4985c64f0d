// The extension module dem._dem (pybind11): scenes parsed and validated by the engine's own parser
// (src/scene.cpp: one schema, one set of messages), sessions on the engine thread (engine.hpp),
// state as NumPy copies, the phase analysis as JSON text. The Python package python/dem/ wraps it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Kokkos_Core.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <toml++/toml.h>

#include "analysis/phase.hpp"
#include "engine.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "simulation.hpp"

namespace py = pybind11;

namespace {

// ---- TOML <-> Python ------------------------------------------------------------------------
py::object toPy(const toml::node& n) {
  if (auto* t = n.as_table()) {
    py::dict d;
    for (auto&& [k, v] : *t) d[py::str(std::string(k.str()))] = toPy(v);
    return std::move(d);
  }
  if (auto* a = n.as_array()) {
    py::list l;
    for (auto&& v : *a) l.append(toPy(v));
    return std::move(l);
  }
  if (auto* s = n.as_string()) return py::str(s->get());
  if (auto* i = n.as_integer()) return py::int_(i->get());
  if (auto* f = n.as_floating_point()) return py::float_(f->get());
  if (auto* b = n.as_boolean()) return py::bool_(b->get());
  throw dem::SceneError("a TOML date or time is not a scene value (scenes use numbers, bools, strings, arrays, tables)");
}

void insertPy(toml::table& t, const std::string& key, py::handle v, const std::string& where);

toml::array toTomlArray(py::handle seq, const std::string& where) {
  toml::array a;
  for (py::handle item : seq) {
    toml::table tmp;
    insertPy(tmp, "v", item, where + "[]");
    a.push_back(std::move(*tmp.get("v")));
  }
  return a;
}

/// Python value -> TOML node under `key` (bool before int: bool is an int in Python).
void insertPy(toml::table& t, const std::string& key, py::handle v, const std::string& where) {
  if (py::isinstance<py::bool_>(v)) t.insert_or_assign(key, v.cast<bool>());
  else if (py::isinstance<py::int_>(v)) t.insert_or_assign(key, v.cast<std::int64_t>());
  else if (py::isinstance<py::float_>(v)) t.insert_or_assign(key, v.cast<double>());
  else if (py::isinstance<py::str>(v)) t.insert_or_assign(key, v.cast<std::string>());
  else if (py::isinstance<py::dict>(v)) {
    toml::table sub;
    for (auto [k, x] : v.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw dem::SceneError(where + ": keys must be strings, got " + std::string(py::repr(k)));
      insertPy(sub, k.cast<std::string>(), x, where + "." + k.cast<std::string>());
    }
    t.insert_or_assign(key, std::move(sub));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    t.insert_or_assign(key, toTomlArray(v, where));
  } else if (py::hasattr(v, "tolist")) {  // NumPy scalars and arrays
    insertPy(t, key, v.attr("tolist")(), where);
  } else {
    throw dem::SceneError(where + ": a " + std::string(py::str(v.get_type().attr("__name__"))) +
                          " has no TOML form (numbers, bools, strings, lists and dicts do)");
  }
}

std::string dictToToml(const py::dict& d) {
  toml::table root;
  for (auto [k, v] : d) {
    if (!py::isinstance<py::str>(k)) throw dem::SceneError("scene dict: keys must be strings, got " + std::string(py::repr(k)));
    insertPy(root, k.cast<std::string>(), v, k.cast<std::string>());
  }
  std::ostringstream os;
  os << toml::toml_formatter(root);
  return os.str();
}

/// The TOML literal of a Python value ("--set key=<literal>").
std::string tomlLiteral(py::handle v) {
  toml::table t;
  insertPy(t, "v", v, "value");
  std::ostringstream os;
  os << toml::toml_formatter(t);
  std::string s = os.str();  // "v = <literal>\n"
  const auto eq = s.find('=');
  s = s.substr(eq + 1);
  while (!s.empty() && (s.front() == ' ')) s.erase(s.begin());
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

const char* kindName(dem::SceneKind k) {
  switch (k) {
    case dem::SceneKind::Impact: return "impact";
    case dem::SceneKind::Tumbler: return "tumbler";
    case dem::SceneKind::Box: return "box";
    case dem::SceneKind::ShearCell: return "shear_cell";
    case dem::SceneKind::Probe: return "probe";
  }
  return "?";
}

// ---- arrays ---------------------------------------------------------------------------------
template <class T>
py::array_t<T> vec1(const std::vector<T>& v) {
  py::array_t<T> a(py::ssize_t(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}
py::array_t<double> vec3(const std::vector<double>& v) {
  py::array_t<double> a({py::ssize_t(v.size() / 3), py::ssize_t(3)});
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

using Scene = std::shared_ptr<const dem::Scene>;

}  // namespace

PYBIND11_MODULE(_dem, m) {
  m.doc() = "The DEM engine's extension module; use the `dem` package (python/dem/).";
  static py::exception<dem::SceneError> scene_error(m, "SceneError", PyExc_ValueError);
  static py::exception<dem::GuardError> guard_error(m, "GuardError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const dem::SceneError& e) {
      scene_error(e.what());
    } catch (const dem::GuardError& e) {
      guard_error(e.what());
    }
  });

  py::class_<dem::Scene, std::shared_ptr<dem::Scene>>(m, "SceneHandle")
      .def_property_readonly("text", [](const dem::Scene& s) { return s.text; })
      .def_property_readonly("source", [](const dem::Scene& s) { return s.source; })
      .def_property_readonly("kind", [](const dem::Scene& s) { return std::string(kindName(s.kind)); });

  m.def("load_scene", [](const std::string& path, const std::vector<std::string>& sets) {
    return std::make_shared<dem::Scene>(dem::loadScene(path, sets));
  }, py::arg("path"), py::arg("overrides") = std::vector<std::string>{});
  m.def("parse_scene", [](const std::string& text, const std::string& source, const std::vector<std::string>& sets) {
    return std::make_shared<dem::Scene>(dem::parseScene(text, source, sets));
  }, py::arg("text"), py::arg("source"), py::arg("overrides") = std::vector<std::string>{});
  m.def("toml_to_dict", [](const std::string& text) {
    try {
      return toPy(toml::parse(std::string_view(text)));
    } catch (const toml::parse_error& e) {
      throw dem::SceneError("TOML parse error: " + std::string(e.description()));
    }
  });
  m.def("dict_to_toml", &dictToToml);
  m.def("toml_literal", [](py::handle v) { return tomlLiteral(v); });
  m.def("phase_json", [](const dem::Scene& s, double shear_rate, double lambda2) {
    dem::phase::Options o;
    o.shear_rate = shear_rate;
    o.lambda2 = lambda2;
    return dem::phase::reportsJson(dem::phase::analyse(s, o));
  }, py::arg("scene"), py::arg("shear_rate") = 0.0, py::arg("lambda2") = 1.0);
  m.def("compiled", [] {
    return "Kokkos " + std::to_string(KOKKOS_VERSION / 10000) + "." + std::to_string(KOKKOS_VERSION / 100 % 100) + "." +
           std::to_string(KOKKOS_VERSION % 100) + "\n" + dem::compiledPhysics();
  });
  m.def("backends", [] {
    std::vector<std::string> b{dem::backendName(dem::defaultBackend())};  // the default first
    for (dem::Backend k : {dem::Backend::OpenMP, dem::Backend::Threads, dem::Backend::Serial})
      if (dem::backendAvailable(k) && k != dem::defaultBackend()) b.push_back(dem::backendName(k));
    return b;
  });
  m.def("shutdown", [] {
    py::gil_scoped_release r;
    dempy::Engine::shutdown();
  });

  using dempy::Session;
  py::class_<Session, std::shared_ptr<Session>>(m, "Session")
      .def(py::init([](const dem::Scene& scene, const std::string& out, bool force, const std::string& backend,
                       int threads, bool quiet) {
             dem::RunOptions o;
             o.out_dir = out;
             o.force = force;
             o.quiet = quiet;
             if (backend != "serial" && backend != "openmp" && backend != "threads")
               throw dem::SceneError("backend '" + backend + "': allowed: serial, openmp, threads");
             o.backend = backend == "serial"    ? dem::Backend::Serial
                         : backend == "threads" ? dem::Backend::Threads
                                                : dem::Backend::OpenMP;
             if (!dem::backendAvailable(o.backend))
               throw dem::SceneError("backend '" + backend + "' is not compiled into this build; available:\n" +
                                     dem::compiledPhysics());
             py::gil_scoped_release r;
             return std::make_shared<Session>(scene, o, threads);
           }),
           py::arg("scene"), py::arg("out_dir"), py::arg("force"), py::arg("backend"), py::arg("threads"), py::arg("quiet"))
      .def("start", [](Session& s) {
        py::gil_scoped_release r;
        s.start();
      })
      .def("run", [](Session& s, long steps, double until, py::object cb, long every, py::object self) {
        return s.run(steps, until, cb.is_none() ? nullptr : cb.ptr(), every, self.ptr());
      })
      .def("close", [](Session& s) {
        py::gil_scoped_release r;
        s.close();
      })
      .def("particles", [](Session& s) {
        dem::ParticleArrays a;
        {
          py::gil_scoped_release r;
          a = s.particles();
        }
        py::dict d;
        d["id"] = vec1(a.id);
        d["position"] = vec3(a.position);
        d["velocity"] = vec3(a.velocity);
        d["angular_velocity"] = vec3(a.angular_velocity);
        d["force"] = vec3(a.force);
        d["torque"] = vec3(a.torque);
        d["radius"] = vec1(a.radius);
        d["mass"] = vec1(a.mass);
        d["species"] = vec1(a.species);
        return d;
      })
      .def("contacts", [](Session& s) {
        dem::ContactArrays c;
        {
          py::gil_scoped_release r;
          c = s.contacts();
        }
        py::dict d;
        d["id_i"] = vec1(c.id_i);
        d["id_j"] = vec1(c.id_j);
        d["overlap"] = vec1(c.overlap);
        d["normal_force"] = vec3(c.normal_force);
        d["tangential_force"] = vec3(c.tangential_force);
        return d;
      })
      .def_property_readonly("time", &Session::time)
      .def_property_readonly("step", &Session::step)
      .def_property_readonly("dt", &Session::dt)
      .def_property_readonly("has_state", &Session::hasView)
      .def_property_readonly("state", [](Session& s) {
        switch (s.state()) {
          case Session::State::Starting: return "starting";
          case Session::State::Running: return "running";
          case Session::State::Paused: return "paused";
          case Session::State::Finished: return "finished";
          case Session::State::Failed: return "failed";
          case Session::State::Closed: return "closed";
        }
        return "?";
      })
      .def_property_readonly("engine_threads", [](Session&) { return dempy::Engine::get(0).threads(); });
}
