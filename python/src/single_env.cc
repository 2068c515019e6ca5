// strider._strider.Env: one walker with Gymnasium's Env calls (the Python
// class strider.BipedalWalker wraps it with the spaces and the seeding rules).
// reset() draws the terrain from the generator state Python passes (its
// np_random's), and rng_state gives the state after the draws back.
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "python/src/action_input.h"
#include "python/src/bindings.h"
#include "python/src/env_slot.h"
#include "python/src/frame_renderer.h"
#include "python/src/generator_state.h"

namespace strider::python {
namespace {

class SingleEnv {
 public:
  explicit SingleEnv(const EnvSpec& spec) : spec_(spec), slot_(spec) {}

  // An episode on the terrain drawn from `rng_state` (numpy's PCG64 state).
  py::tuple Reset(const StateTuple& rng_state) {
    slot_.set_rng_state(FromTuple(rng_state));
    py::array_t<float> obs(slot_.obs_size());
    slot_.Reset(std::nullopt, obs.mutable_data());
    return py::make_tuple(std::move(obs), py::dict());
  }

  StateTuple rng_state() const { return ToTuple(slot_.rng_state()); }

  py::tuple Step(py::handle action) {
    if (!slot_.started()) throw ResetNeeded("step() before reset(): call reset() first");
    if (slot_.over()) {
      throw ResetNeeded(
          "step() after the episode ended (terminated or truncated): call reset() to start "
          "the next one");
    }
    const ActionBatch batch(action, 1, true, "action");
    const env::Action a = batch.row(0);
    py::array_t<float> obs(slot_.obs_size());
    float* out = obs.mutable_data();
    SlotStep r;
    {
      py::gil_scoped_release nogil;
      r = slot_.Step(a, out);
    }
    return py::make_tuple(std::move(obs), r.reward, r.terminated, r.truncated, py::dict());
  }

  py::array_t<uint8_t> Render(double scale) { return frames_.Draw(slot_, scale); }

  // The current episode's terrain: the reference's terrain_x, terrain_y, the
  // obstacles' polygons and the initial force.
  py::dict Terrain() const {
    if (!slot_.started()) throw ResetNeeded("terrain() before reset(): call reset() first");
    const env::Terrain& t = slot_.walker().terrain();
    py::dict d;
    d["hardcore"] = t.hardcore;
    d["x"] = py::array_t<double>(t.x.size(), t.x.data());
    d["y"] = py::array_t<double>(t.y.size(), t.y.data());
    d["init_force_x"] = t.init_force_x;
    py::list obstacles;
    for (const env::Obstacle& o : t.obstacles) {
      py::list vertices;
      for (const env::Point& p : o.vertices) vertices.append(py::make_tuple(p.x, p.y));
      py::dict od;
      od["kind"] = env::ObstacleKindName(o.kind);
      od["i"] = o.i;
      od["step"] = o.step;
      od["vertices"] = vertices;
      obstacles.append(od);
    }
    d["obstacles"] = obstacles;
    return d;
  }

  int obs_size() const { return slot_.obs_size(); }
  bool started() const { return slot_.started(); }
  bool over() const { return slot_.over(); }
  int max_episode_steps() const { return slot_.walker().max_episode_steps(); }
  int elapsed_steps() const { return slot_.episode_length(); }
  double episode_return() const { return slot_.episode_return(); }

 private:
  EnvSpec spec_;
  EnvSlot slot_;
  FrameRenderer frames_;
};

}  // namespace

void BindSingleEnv(py::module_& m) {
  py::class_<SingleEnv>(m, "Env", "One walker (strider.BipedalWalker wraps it).")
      .def(py::init([](bool hardcore, int history, int max_episode_steps, double difficulty,
                       const std::string& obstacles) {
             return SingleEnv(
                 MakeEnvSpec(hardcore, history, max_episode_steps, difficulty, obstacles));
           }),
           py::arg("hardcore") = false, py::arg("history") = 1, py::arg("max_episode_steps") = 0,
           py::arg("difficulty") = 1.0, py::arg("obstacles") = "all")
      .def("reset", &SingleEnv::Reset, py::arg("rng_state"),
           "Starts an episode on the terrain drawn from rng_state, numpy's PCG64 state as "
           "(state_hi, state_lo, inc_hi, inc_lo, has_uint32, uinteger). Returns (obs, info).")
      .def_property_readonly("rng_state", &SingleEnv::rng_state,
                             "The generator's state after the last reset's draws (a tuple as "
                             "reset takes).")
      .def("step", &SingleEnv::Step, py::arg("action"),
           "Returns (obs, reward, terminated, truncated, info).")
      .def("render", &SingleEnv::Render, py::arg("scale") = 1.0,
           "The current frame as a (400*scale, 600*scale, 3) uint8 RGB array.")
      .def("terrain", &SingleEnv::Terrain)
      .def_property_readonly("obs_size", &SingleEnv::obs_size)
      .def_property_readonly("started", &SingleEnv::started)
      .def_property_readonly("over", &SingleEnv::over)
      .def_property_readonly("max_episode_steps", &SingleEnv::max_episode_steps)
      .def_property_readonly("elapsed_steps", &SingleEnv::elapsed_steps)
      .def_property_readonly("episode_return", &SingleEnv::episode_return);
}

}  // namespace strider::python
