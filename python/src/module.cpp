// swarm_dds._core: the in-process environment for Python (docs/python.md).
// The protocol objects (ParallelEnv, the spaces, the batched env's wrapper)
// are Python, in swarm_dds/; this module holds what must run at C++ speed:
// one environment (Env) stepped from numpy actions, a batch of them stepped
// on worker threads with the GIL released (BatchEnv), and the C++ baselines
// (Team), so that a Python loop can reproduce `swarm episode`'s digests.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "agents/compact_input.hpp"
#include "cli/render.hpp"
#include "core/digest.hpp"
#include "core/rng.hpp"
#include "core/scenario.hpp"
#include "policies/rollout.hpp"
#include "python/src/step_pool.hpp"
#include "sim/env.hpp"

namespace py = pybind11;

namespace swarm::python {
namespace {

constexpr int kActions = 5;  // stay, north, south, west, east (docs/model.md §5)

enum class ObservationKind { kNone, kPlanes, kCompact };

ObservationKind parse_observation(const std::string& name) {
  if (name == "planes") return ObservationKind::kPlanes;
  if (name == "compact") return ObservationKind::kCompact;
  if (name == "none") return ObservationKind::kNone;
  throw py::value_error("observation '" + name + "' is not one of: planes, compact, none");
}

core::Scenario load(const std::string& path, const std::vector<std::string>& overrides, const std::string& features) {
  try {
    core::Scenario scenario = core::load_scenario_file(path, overrides);
    if (!features.empty()) {
      scenario.features = core::features_preset(features);
      core::validate(scenario);
    }
    return scenario;
  } catch (const std::exception& error) {
    throw py::value_error(std::string("bad scenario: ") + error.what());
  }
}

agents::CompactLayout compact_layout(const agents::ObservationLayout& planes, int window_radius, int pooled) {
  if (window_radius < 0 || window_radius > planes.size)
    throw py::value_error("window_radius " + std::to_string(window_radius) + " is not in 0.." +
                          std::to_string(planes.size) + " (the grid's size)");
  if (pooled < 1 || pooled > planes.size)
    throw py::value_error("pooled " + std::to_string(pooled) + " is not in 1.." + std::to_string(planes.size) +
                          " (the grid's size)");
  return agents::CompactLayout::make(planes, window_radius, pooled);
}

// What `swarm episode --json` writes of an episode, as a dict.
py::dict metrics_dict(const sim::EpisodeMetrics& m, std::uint64_t seed, std::uint64_t digest) {
  py::dict d;
  d["seed"] = seed;
  d["return"] = m.episode_return;
  d["success"] = m.success;
  d["verified"] = m.verified;
  d["length"] = m.length;
  d["false_claims"] = m.false_claims;
  d["blocked_steps"] = m.blocked_steps;
  d["peak_aoi"] = m.peak_freshness;
  d["mean_aoi"] = m.mean_freshness;
  d["records_buffered"] = m.records_buffered;
  d["records_synced"] = m.records_synced;
  d["records_dropped"] = m.records_dropped;
  d["conflicts"] = m.conflicts;
  d["outage_steps"] = m.outage_steps;
  d["records_delayed"] = m.records_delayed;
  d["delay_steps"] = m.delay_steps;
  d["digest"] = core::to_hex(digest);
  return d;
}

// Throws ValueError naming the first bad action: `count` of them, UAV-major per env.
void check_actions(const std::int64_t* actions, std::size_t count, int uavs) {
  for (std::size_t i = 0; i < count; ++i) {
    if (actions[i] >= 0 && actions[i] < kActions) continue;
    const std::size_t env = i / static_cast<std::size_t>(uavs), uav = i % static_cast<std::size_t>(uavs);
    throw py::value_error("action " + std::to_string(actions[i]) + " of uav_" + std::to_string(uav) +
                          (count > static_cast<std::size_t>(uavs) ? " in environment " + std::to_string(env) : "") +
                          " is not one of 0 stay, 1 north, 2 south, 3 west, 4 east");
  }
}

using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

// The actions as a C-contiguous int64 array of `shape`; ValueError otherwise.
IntArray action_array(const py::handle& given, const std::vector<py::ssize_t>& shape) {
  py::array raw = py::array::ensure(given);
  if (!raw) throw py::value_error("actions must be an array of integers");
  if (raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u')
    throw py::value_error("actions must be integers, not " + std::string(py::str(raw.dtype())));
  IntArray actions = IntArray::ensure(raw);
  std::vector<py::ssize_t> got(actions.shape(), actions.shape() + actions.ndim());
  if (got != shape) {
    auto text = [](const std::vector<py::ssize_t>& s) {
      std::string out = "(";
      for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
      return out + (s.size() == 1 ? ",)" : ")");
    };
    throw py::value_error("actions have shape " + text(got) + "; expected " + text(shape));
  }
  return actions;
}

// Writes every UAV's observation of `env` as `kind` to out, [K, ...]: the
// planes as they are, or the compact inputs (through `compact`, which pools
// what the UAVs share once).
void write_observations(const sim::Env& env, ObservationKind kind, sim::CompactInputs& compact, float* out) {
  if (kind == ObservationKind::kCompact) return compact.write(env, out);
  if (kind != ObservationKind::kPlanes) return;
  const std::size_t floats = env.observation_layout().floats();
  for (int k = 0; k < env.uav_count(); ++k)
    std::memcpy(out + floats * static_cast<std::size_t>(k), env.observation(k).data, floats * sizeof(float));
}

// One environment, stepped by the ParallelEnv of swarm_dds/parallel.py.
class Env {
 public:
  Env(const std::string& scenario, const std::vector<std::string>& overrides, const std::string& features,
      int window_radius, int pooled)
      : env_(load(scenario, overrides, features)),
        compact_(compact_layout(env_.observation_layout(), window_radius, pooled)),
        compact_inputs_(compact_) {}

  void reset(std::uint64_t seed) {
    env_.reset(seed);
    seed_ = seed;
    ++episode_;
    started_ = true;
  }

  // Returns (team reward, done, success).
  py::tuple step(const py::handle& given) {
    if (!started_) throw py::value_error("step() before reset(): reset the environment first");
    if (env_.done()) throw py::value_error("step() after the episode ended: call reset() first");
    const IntArray actions = action_array(given, {env_.uav_count()});
    check_actions(actions.data(), static_cast<std::size_t>(env_.uav_count()), env_.uav_count());
    actions_.assign(actions.data(), actions.data() + env_.uav_count());
    const sim::StepResult& r = env_.step(actions_);
    return py::make_tuple(r.reward, r.done, r.success);
  }

  // Every UAV's observation as a new array [K, C, L, L] (planes) or [K, D] (compact).
  py::array_t<float> observations(const std::string& kind_name) const {
    const ObservationKind kind = parse_observation(kind_name);
    if (kind == ObservationKind::kNone) throw py::value_error("observations('none') has nothing to return");
    py::array_t<float> out(observation_shape(kind, true));
    write_observations(env_, kind, compact_inputs_, out.mutable_data());
    return out;
  }

  // UAV k's planes in place, read-only: valid until the next step or reset.
  py::array planes_view(int uav, const py::object& owner) const {
    check_uav(uav);
    const auto& layout = env_.observation_layout();
    py::array view(py::dtype::of<float>(), {layout.channels, layout.size, layout.size}, env_.observation(uav).data,
                   owner);
    view.attr("setflags")(py::arg("write") = false);
    return view;
  }

  std::vector<py::ssize_t> observation_shape(ObservationKind kind, bool all_uavs) const {
    std::vector<py::ssize_t> shape;
    if (all_uavs) shape.push_back(env_.uav_count());
    const auto& layout = env_.observation_layout();
    if (kind == ObservationKind::kPlanes) shape.insert(shape.end(), {layout.channels, layout.size, layout.size});
    else shape.push_back(static_cast<py::ssize_t>(compact_.floats()));
    return shape;
  }

  py::dict metrics() const { return metrics_dict(env_.metrics(), seed_, env_.digest()); }

  py::array_t<std::uint8_t> render() const {
    if (!started_) throw py::value_error("render() before reset(): reset the environment first");
    cli::RgbImage image = cli::render_step_rgb(env_);
    py::array_t<std::uint8_t> out({image.height, image.width, 3});
    std::memcpy(out.mutable_data(), image.rgb.data(), image.rgb.size());
    return out;
  }

  void check_uav(int uav) const {
    if (uav < 0 || uav >= env_.uav_count())
      throw py::value_error("uav " + std::to_string(uav) + " is not in 0.." + std::to_string(env_.uav_count() - 1));
  }

  const sim::Env& env() const { return env_; }
  std::uint64_t seed() const { return seed_; }
  long long episode() const { return episode_; }
  bool started() const { return started_; }

 private:
  sim::Env env_;
  agents::CompactLayout compact_;
  mutable sim::CompactInputs compact_inputs_;  // a cache (the episode's pooled blockage), not state
  std::vector<int> actions_;
  std::uint64_t seed_ = 0;
  long long episode_ = 0;  // episodes begun
  bool started_ = false;
};

// The C++ baselines (or any policy spec of `swarm episode`) acting on an Env:
// one policy per UAV, reseeded as `swarm episode` reseeds them whenever the
// env has begun a new episode.
class Team {
 public:
  Team(const std::string& spec, const Env& env) : env_(env) {
    try {
      team_ = policies::make_team(spec, env.env().scenario());
    } catch (const std::exception& error) {
      throw py::value_error(error.what());
    }
  }
  IntArray actions() {
    if (!env_.started()) throw py::value_error("Team.actions() before the environment's reset()");
    if (episode_ != env_.episode()) {
      for (std::size_t k = 0; k < team_.size(); ++k)
        team_[k]->reset(core::derive_seed(env_.seed(), core::Stream::kPolicy, k));
      episode_ = env_.episode();
    }
    IntArray out(static_cast<py::ssize_t>(team_.size()));
    for (std::size_t k = 0; k < team_.size(); ++k)
      out.mutable_data()[k] = team_[k]->act(env_.env().observation(static_cast<int>(k)));
    return out;
  }

 private:
  const Env& env_;
  std::vector<std::unique_ptr<policies::Policy>> team_;
  long long episode_ = -1;
};

// N environments of K UAVs stepped in one call. Episode j of the batch
// (counted in the order episodes begin: environments in index order at the
// start, then each as its last episode ends, in index order within a step) is
// drawn from derive_seed(seed, kWorld, j), as `swarm train` draws its own;
// every episode's seed is reported, so any of them replays alone.
class BatchEnv {
 public:
  BatchEnv(const std::string& scenario, const std::vector<std::string>& overrides, const std::string& features,
           int count, std::uint64_t seed, const std::string& observation, int window_radius, int pooled, int threads)
      : kind_(parse_observation(observation)), seed_(seed), pool_(check_threads(threads)) {
    if (count < 1) throw py::value_error("num_envs " + std::to_string(count) + " is not at least 1");
    const core::Scenario loaded = load(scenario, overrides, features);
    envs_.reserve(static_cast<std::size_t>(count));
    for (int e = 0; e < count; ++e) envs_.emplace_back(loaded, sim::EnvOptions{kind_ != ObservationKind::kNone});
    uavs_ = loaded.uav_count;
    compact_ = compact_layout(envs_[0].observation_layout(), window_radius, pooled);
    compact_inputs_.assign(envs_.size(), sim::CompactInputs(compact_));
    per_uav_ = kind_ == ObservationKind::kNone  ? 0
               : kind_ == ObservationKind::kPlanes ? envs_[0].observation_layout().floats()
                                                   : compact_.floats();
    const std::size_t slots = envs_.size() * static_cast<std::size_t>(uavs_);
    observations_.assign(slots * per_uav_, 0.0f);
    final_observations_.assign(slots * per_uav_, 0.0f);
    rewards_.assign(slots, 0.0);
    terminated_.assign(slots, 0);
    truncated_.assign(slots, 0);
    seeds_.assign(envs_.size(), 0);
    step_actions_.assign(envs_.size(), std::vector<int>(static_cast<std::size_t>(uavs_)));
    results_.resize(envs_.size());
  }

  // Starts every environment's next episode (episodes 0..N−1 on the first
  // call). A seed starts the count again from episode 0 of that seed.
  void reset(std::optional<std::uint64_t> seed, const py::object& out) {
    target_ = target(out);
    if (seed) {
      seed_ = *seed;
      episodes_begun_ = 0;
    }
    for (std::size_t e = 0; e < envs_.size(); ++e) begin(e);
    std::fill(rewards_.begin(), rewards_.end(), 0.0);
    std::fill(terminated_.begin(), terminated_.end(), 0);
    std::fill(truncated_.begin(), truncated_.end(), 0);
    started_ = true;
  }

  // Steps every environment once; those whose episode ends are reset at once
  // (their final observation kept). Returns the episodes that ended, as dicts.
  // `out`, when given, is a new [N, K, ...] float32 array the observations are
  // written into instead of the batch's own buffer (a copy saved).
  py::list step(const py::handle& given, const py::object& out) {
    if (!started_) throw py::value_error("step() before reset(): reset the environments first");
    target_ = target(out);
    const IntArray actions = action_array(given, {static_cast<py::ssize_t>(envs_.size()), uavs_});
    check_actions(actions.data(), envs_.size() * static_cast<std::size_t>(uavs_), uavs_);
    {
      py::gil_scoped_release release;
      pool_.run(static_cast<int>(envs_.size()), [&](int begin, int end) {
        for (int e = begin; e < end; ++e) step_one(static_cast<std::size_t>(e), actions.data());
      });
    }
    py::list ended;
    for (std::size_t e = 0; e < envs_.size(); ++e) {
      if (!results_[e].done) continue;
      ended.append(finished(e));
      std::copy_n(target_ + e * per_env(), per_env(), slot(final_observations_, e));
      begin(e);
    }
    return ended;
  }

  // None when the batch builds no observations.
  py::object observations(const py::object& owner) { return view(observations_.data(), owner); }
  py::object final_observations(const py::object& owner) { return view(final_observations_.data(), owner); }
  py::array rewards(const py::object& owner) { return per_uav(py::dtype::of<double>(), rewards_.data(), owner); }
  py::array terminated(const py::object& owner) { return per_uav(py::dtype("bool"), terminated_.data(), owner); }
  py::array truncated(const py::object& owner) { return per_uav(py::dtype("bool"), truncated_.data(), owner); }
  std::vector<std::uint64_t> seeds() const { return seeds_; }
  int size() const { return static_cast<int>(envs_.size()); }
  int uavs() const { return uavs_; }
  std::vector<py::ssize_t> observation_shape() const {
    if (kind_ == ObservationKind::kPlanes) {
      const auto& layout = envs_[0].observation_layout();
      return {layout.channels, layout.size, layout.size};
    }
    if (kind_ == ObservationKind::kCompact) return {static_cast<py::ssize_t>(compact_.floats())};
    return {};
  }
  const sim::Env& env(int e) const {
    if (e < 0 || e >= size()) throw py::value_error("environment " + std::to_string(e) + " is not in 0.." +
                                                    std::to_string(size() - 1));
    return envs_[static_cast<std::size_t>(e)];
  }

 private:
  static int check_threads(int threads) {
    if (threads < 1) throw py::value_error("threads " + std::to_string(threads) + " is not at least 1");
    return threads;
  }

  std::size_t per_env() const { return per_uav_ * static_cast<std::size_t>(uavs_); }
  float* slot(std::vector<float>& buffer, std::size_t e) { return buffer.data() + e * per_env(); }

  // Where this call's observations go: `out` (checked) or the batch's own buffer.
  float* target(const py::object& out) {
    if (out.is_none() || kind_ == ObservationKind::kNone) return observations_.data();
    auto array = py::array_t<float, py::array::c_style>::ensure(out);
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(envs_.size()), uavs_};
    for (auto dim : observation_shape()) shape.push_back(dim);
    if (!array || !py::isinstance<py::array_t<float>>(out) ||
        std::vector<py::ssize_t>(array.shape(), array.shape() + array.ndim()) != shape ||
        !(array.flags() & py::array::c_style) || !array.writeable())
      throw py::value_error("out must be a writeable C-contiguous float32 array of the observations' shape");
    return array.mutable_data();
  }

  void begin(std::size_t e) {
    seeds_[e] = core::derive_seed(seed_, core::Stream::kWorld, static_cast<std::uint64_t>(episodes_begun_++));
    envs_[e].reset(seeds_[e]);
    observe(e);
  }

  void step_one(std::size_t e, const std::int64_t* all_actions) {
    std::vector<int>& actions = step_actions_[e];
    const std::int64_t* mine = all_actions + e * static_cast<std::size_t>(uavs_);
    for (int k = 0; k < uavs_; ++k) actions[static_cast<std::size_t>(k)] = static_cast<int>(mine[k]);
    const sim::StepResult& r = envs_[e].step(actions);
    results_[e] = r;
    const bool truncation = r.done && !r.success;  // the horizon, not the mission, ended it
    for (int k = 0; k < uavs_; ++k) {
      const std::size_t i = e * static_cast<std::size_t>(uavs_) + static_cast<std::size_t>(k);
      rewards_[i] = r.reward;
      terminated_[i] = r.done && r.success ? 1 : 0;
      truncated_[i] = truncation ? 1 : 0;
    }
    observe(e);
  }

  void observe(std::size_t e) {  // environment e's observations, into this call's target
    if (kind_ == ObservationKind::kNone) return;
    write_observations(envs_[e], kind_, compact_inputs_[e], target_ + e * per_env());
  }

  py::dict finished(std::size_t e) {
    py::dict d = metrics_dict(envs_[e].metrics(), seeds_[e], envs_[e].digest());
    d["env"] = e;
    return d;
  }

  py::object view(float* data, const py::object& owner) {
    if (kind_ == ObservationKind::kNone) return py::none();
    std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(envs_.size()), uavs_};
    for (auto s : observation_shape()) shape.push_back(s);
    return py::array(py::dtype::of<float>(), shape, data, owner);
  }
  py::array per_uav(const py::dtype& type, void* data, const py::object& owner) {
    return py::array(type, {static_cast<py::ssize_t>(envs_.size()), static_cast<py::ssize_t>(uavs_)}, data, owner);
  }

  ObservationKind kind_;
  std::uint64_t seed_;
  StepPool pool_;
  std::vector<sim::Env> envs_;
  int uavs_ = 0;
  agents::CompactLayout compact_;
  std::vector<sim::CompactInputs> compact_inputs_;  // per environment
  std::size_t per_uav_ = 0;
  std::vector<float> observations_, final_observations_;
  float* target_ = nullptr;  // this call's observations: observations_ or the caller's array
  std::vector<double> rewards_;
  std::vector<std::uint8_t> terminated_, truncated_;  // numpy bool, a byte each
  std::vector<std::uint64_t> seeds_;
  std::vector<std::vector<int>> step_actions_;
  std::vector<sim::StepResult> results_;
  long long episodes_begun_ = 0;
  bool started_ = false;
};

}  // namespace
}  // namespace swarm::python

PYBIND11_MODULE(_core, m) {
  using namespace swarm::python;
  m.doc() = "swarm-dds's in-process environment at C++ speed (docs/python.md); use swarm_dds, not this module";
  m.attr("ACTIONS") = kActions;

  py::class_<Env>(m, "Env")
      .def(py::init<const std::string&, const std::vector<std::string>&, const std::string&, int, int>(),
           py::arg("scenario"), py::arg("overrides"), py::arg("features"), py::arg("window_radius"), py::arg("pooled"))
      .def("reset", &Env::reset, py::arg("seed"))
      .def("step", &Env::step, py::arg("actions"))
      .def("observations", &Env::observations, py::arg("kind"))
      .def("planes_view", [](const py::object& self, int uav) { return self.cast<const Env&>().planes_view(uav, self); })
      .def("observation_shape",
           [](const Env& e, const std::string& kind) { return e.observation_shape(parse_observation(kind), false); })
      .def("metrics", &Env::metrics)
      .def("render", &Env::render)
      .def("digest", [](const Env& e) { return swarm::core::to_hex(e.env().digest()); })
      .def_property_readonly("uav_count", [](const Env& e) { return e.env().uav_count(); })
      .def_property_readonly("grid_size", [](const Env& e) { return e.env().scenario().grid_size; })
      .def_property_readonly("horizon", [](const Env& e) { return e.env().scenario().horizon; })
      .def_property_readonly("scenario_seed", [](const Env& e) { return e.env().scenario().seed; })
      .def_property_readonly("time", [](const Env& e) { return e.env().time(); })
      .def_property_readonly("done", [](const Env& e) { return e.env().done(); })
      .def_property_readonly("seed", &Env::seed)
      .def_property_readonly("started", &Env::started)
      .def_property_readonly("channel_names",
                             [](const Env& e) {
                               const auto& l = e.env().observation_layout();
                               std::vector<std::string> names(static_cast<std::size_t>(l.channels));
                               if (l.belief >= 0) {
                                 if (l.belief_channels == 1) names[static_cast<std::size_t>(l.belief)] = "p";
                                 else
                                   for (int c = 0; c < 3; ++c)
                                     names[static_cast<std::size_t>(l.belief + c)] = c == 0 ? "m_T" : c == 1 ? "m_N" : "m_U";
                               }
                               if (l.blockage >= 0) names[static_cast<std::size_t>(l.blockage)] = "blockage";
                               if (l.position >= 0) names[static_cast<std::size_t>(l.position)] = "position";
                               if (l.freshness >= 0) names[static_cast<std::size_t>(l.freshness)] = "freshness";
                               return names;
                             })
      .def("position",
           [](const Env& e, int uav) {
             e.check_uav(uav);
             const auto cell = e.env().position(uav);
             return py::make_tuple(cell.x, cell.y);
           })
      .def("linked", [](const Env& e, int uav) {
        e.check_uav(uav);
        return e.env().linked(uav);
      });

  py::class_<Team>(m, "Team")
      .def(py::init<const std::string&, const Env&>(), py::arg("spec"), py::arg("env"), py::keep_alive<1, 3>())
      .def("actions", &Team::actions);

  py::class_<BatchEnv>(m, "BatchEnv")
      .def(py::init<const std::string&, const std::vector<std::string>&, const std::string&, int, std::uint64_t,
                    const std::string&, int, int, int>(),
           py::arg("scenario"), py::arg("overrides"), py::arg("features"), py::arg("num_envs"), py::arg("seed"),
           py::arg("observation"), py::arg("window_radius"), py::arg("pooled"), py::arg("threads"))
      .def("reset", &BatchEnv::reset, py::arg("seed") = py::none(), py::arg("out") = py::none())
      .def("step", &BatchEnv::step, py::arg("actions"), py::arg("out") = py::none())
      .def("observations", [](py::object self) { return self.cast<BatchEnv&>().observations(self); })
      .def("final_observations", [](py::object self) { return self.cast<BatchEnv&>().final_observations(self); })
      .def("rewards", [](py::object self) { return self.cast<BatchEnv&>().rewards(self); })
      .def("terminated", [](py::object self) { return self.cast<BatchEnv&>().terminated(self); })
      .def("truncated", [](py::object self) { return self.cast<BatchEnv&>().truncated(self); })
      .def("seeds", &BatchEnv::seeds)
      .def("digest", [](const BatchEnv& b, int e) { return swarm::core::to_hex(b.env(e).digest()); })
      .def_property_readonly("num_envs", &BatchEnv::size)
      .def_property_readonly("uav_count", &BatchEnv::uavs)
      .def_property_readonly("observation_shape", &BatchEnv::observation_shape);

  m.def("scenario_keys", &swarm::core::scenario_keys, "every scenario key with its default and range");
  m.def("policy_names", [] { return std::string(swarm::policies::kPolicyNames); });
}
