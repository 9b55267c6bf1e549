#include "policies/torch_plugin.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace swarm::policies {

namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_loaded{false};

std::string plugin_path() {
  if (const char* given = std::getenv("SWARM_TORCH_PLUGIN"); given && *given) return given;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  return ((error ? fs::path(".") : exe.parent_path()) / "libswarm_torch.so").string();
}

const TorchPlugin* load(const std::string& path, std::string& why) {
  // RTLD_LOCAL: the plugin's copies of the project's code stay its own (its
  // exports are limited to the one entry point anyway); never closed, since
  // the policies it makes live until the process ends.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* error = dlerror();
    why = error ? error : "dlopen failed";
    if (!fs::exists(path)) why = "no such file (this build has no libtorch: install libtorch-dev and rebuild)";
    return nullptr;
  }
  using Entry = const TorchPlugin* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, "swarm_torch_plugin"));
  if (!entry) {
    why = "it has no swarm_torch_plugin entry point";
    return nullptr;
  }
  const TorchPlugin* plugin = entry();
  if (!plugin || plugin->version != kTorchPluginVersion) {
    why = "it is of another version (" + std::to_string(plugin ? plugin->version : 0) + ", this build wants " +
          std::to_string(kTorchPluginVersion) + "): rebuild";
    return nullptr;
  }
  return plugin;
}

}  // namespace

const TorchPlugin& torch_plugin(const std::string& what_needs_it) {
  static std::mutex mutex;
  static const TorchPlugin* plugin = nullptr;
  static std::string path, why;
  std::lock_guard<std::mutex> lock(mutex);
  if (!plugin && why.empty()) {
    path = plugin_path();
    plugin = load(path, why);
    g_loaded = plugin != nullptr;
  }
  if (!plugin) throw std::invalid_argument(what_needs_it + " needs the libtorch plugin " + path + ": " + why);
  return *plugin;
}

bool torch_plugin_loaded() { return g_loaded.load(); }

}  // namespace swarm::policies
