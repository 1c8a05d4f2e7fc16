#pragma once
// The base of every plugin, its export descriptor and the AOM_PLUGIN macro.
//
// A plugin is a class deriving one kind's interface (camera.hpp, arm.hpp, ...)
// plus one line in its source file:
//
//     AOM_PLUGIN(camera, SimKinectV1, "sim_kinect_v1")
//
// The line must stand in the namespace of the class, with the class's
// unqualified name. It emits a constant descriptor into the library's
// `aom_plugins` section; the host lists the section through the exported
// function `aom_plugin_table`, reads name, kind, version, ABI version and the
// parameter schema, and constructs nothing until a config asks for it.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <type_traits>

#include "context.hpp"
#include "errors.hpp"
#include "params.hpp"
#include "state.hpp"
#include "version.hpp"

namespace aom {

namespace detail {
/// Re-throws the exception in flight as a copy made by the calling code. An
/// exception a plugin throws is an object of the plugin's library (its vtable
/// lives there): caught after the last instance of that library is gone, and
/// the library unloaded with it, it would crash. The copy keeps the aom type
/// and the message; other std exceptions become aom::Error with their text.
[[noreturn]] inline void rethrowAsCallersCopy() {
  try {
    throw;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    throw ConfigError(e.key(), e.key().empty() ? what : what.substr(e.key().size() + 2));
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(e.what());
  } catch (const DeviceError& e) {
    throw DeviceError(e.what());
  } catch (const PluginLoadError& e) {
    throw PluginLoadError(e.what());
  } catch (const Error& e) {
    throw Error(e.what());
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
}
}  // namespace detail

class Plugin {
 public:
  Plugin() = default;
  Plugin(const Plugin&) = delete;
  Plugin& operator=(const Plugin&) = delete;
  virtual ~Plugin() = default;

  /// The kind this plugin implements ("camera", ...); set by the kind's interface.
  virtual const char* kind() const = 0;

  /// Called once by the host after construction, with validated parameters.
  void configure(const Params& params, Context& context) {
    if (context_ != nullptr) throw Error(context.instanceId() + ": configure() called twice");
    context_ = &context;
    watched("configure", [&] { onConfigure(params, context); });
  }
  bool configured() const { return context_ != nullptr; }

  /// Resume support (`aom run --resume`): the bytes that make this
  /// instance's next results what they would have been without the
  /// interruption: random generators, points carried between calls, a
  /// simulated world. The host saves them after every pipeline step and
  /// restores them into a freshly configured instance. Plugins whose results
  /// depend only on their inputs and parameters save nothing.
  std::string saveState() const {
    StateWriter out;
    watched("save_state", [&] {
      saveKindState(out);
      onSaveState(out);
    });
    return out.take();
  }
  void restoreState(const std::string& bytes) {
    StateReader in(bytes, "instance '" + id() + "'");
    watched("restore_state", [&] {
      restoreKindState(in);
      onRestoreState(in);
    });
    in.expectEnd();
  }

  /// Plugins without parameters inherit this empty schema.
  static ParamSchema parameters() { return {}; }
  /// One line shown by `aom plugins`; a plugin shadows it.
  static constexpr const char* kSummary = "";

 protected:
  /// Read parameters, check rules that span several keys, acquire resources.
  virtual void onConfigure(const Params& params, Context& context) { (void)params, (void)context; }
  /// The plugin's own state (see saveState); restore reads it back in the same order.
  virtual void onSaveState(StateWriter& out) const { (void)out; }
  virtual void onRestoreState(StateReader& in) { (void)in; }

  // No call to kind() here: every kind's public methods inline this, and GCC 12
  // (-O3, IPA-CP clones) then references the inline final kind() of a kind
  // whose vtable the calling file never emits, an undefined symbol at link time.
  Context& context() const {
    if (context_ == nullptr) throw Error("a plugin was used before configure(); the host configures every instance first");
    return *context_;
  }
  Logger& log() const { return context().logger(); }

  /// State kept by a kind's interface itself (a camera's frame counter).
  virtual void saveKindState(StateWriter& out) const { (void)out; }
  virtual void restoreKindState(StateReader& in) { (void)in; }
  const std::string& id() const { return context().instanceId(); }

  /// Runs `body` under the watchdog (Context::callStarted) without recording
  /// its duration: the calls around the pipeline's steps (configure, state).
  template <class Body>
  void watched(const char* operation, Body&& body) const {
    struct Watch {
      Context& context;
      Watch(Context& c, const char* op) : context(c) { context.callStarted(op); }
      ~Watch() { context.callEnded(); }
    } watch{context(), operation};
    try {
      body();
    } catch (...) {
      detail::rethrowAsCallersCopy();
    }
  }

  /// Runs `body`, records its duration under `operation` and returns its result.
  /// The kinds' public methods use it so that every plugin is timed alike,
  /// and watched alike (Context::callStarted).
  template <class Body>
  decltype(auto) timed(const char* operation, Body&& body) const {
    struct Stopwatch {
      Context& context;
      const char* operation;
      std::chrono::steady_clock::time_point start;
      Stopwatch(Context& c, const char* op) : context(c), operation(op) {
        context.callStarted(operation);
        start = std::chrono::steady_clock::now();
      }
      ~Stopwatch() {
        const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
        context.callEnded();  // first: after a watchdog stop it never returns, and the timings are being written
        context.recordTiming(operation, elapsed.count());
      }
    } stopwatch{context(), operation};
    try {
      return body();
    } catch (...) {
      detail::rethrowAsCallersCopy();
    }
  }

 private:
  Context* context_ = nullptr;
};

template <class Kind>
Kind& Context::checkedCast(Plugin* plugin, const std::string& id) {
  static_assert(std::is_base_of_v<Plugin, Kind>, "Context::instance<Kind>: Kind must be a plugin kind");
  if (std::string(plugin->kind()) != Kind::kKind)
    throw ConfigError(id, std::string("is a ") + plugin->kind() + " instance, but a " + Kind::kKind +
                              " is needed here; point this key at a " + Kind::kKind + " instance");
  // The kind string was checked above; static_cast avoids relying on RTTI
  // across shared libraries.
  return *static_cast<Kind*>(plugin);
}

/// Layout of an exported plugin descriptor. The first three fields never move
/// so that a host can recognise a descriptor from any SDK version and refuse it
/// by its ABI version before reading anything else.
struct PluginDescriptor {
  std::uint32_t magic;            ///< kDescriptorMagic
  std::uint32_t abi_version;      ///< AOM_SDK_ABI_VERSION the plugin was built with
  std::uint32_t descriptor_size;  ///< sizeof(PluginDescriptor) as the plugin saw it
  const char* kind;
  const char* name;
  const char* version;  ///< the plugin library's version (aom_add_plugin VERSION)
  const char* summary;
  ParamSchema (*parameters)();
  Plugin* (*create)();
};

constexpr std::uint32_t kDescriptorMagic = 0x414f4d50;  // "AOMP"

/// Signature of the function every plugin library exports as `aom_plugin_table`.
using PluginTableFunction = const PluginDescriptor* const* (*)(std::size_t* count);

/// Maps the kind token of AOM_PLUGIN to its interface; each kind header adds one.
namespace kinds {}

}  // namespace aom

#ifndef AOM_PLUGIN_VERSION
#define AOM_PLUGIN_VERSION "0.0.0"
#endif

// Start and end of the descriptor section, provided by the linker for every
// section whose name is a C identifier. Hidden, so that each library sees its
// own; weak, so that a program without plugins (the host) links with null.
extern "C" __attribute__((visibility("hidden"), weak)) const ::aom::PluginDescriptor* const __start_aom_plugins[];
extern "C" __attribute__((visibility("hidden"), weak)) const ::aom::PluginDescriptor* const __stop_aom_plugins[];

/// The descriptor table of the library that contains the caller. Inline: every
/// source file that includes this header emits it and the linker keeps one.
extern "C" __attribute__((visibility("default"), used)) inline const ::aom::PluginDescriptor* const*
aom_plugin_table(std::size_t* count) {
  *count = static_cast<std::size_t>(__stop_aom_plugins - __start_aom_plugins);
  return __start_aom_plugins;
}

#define AOM_PLUGIN(kind_token, Class, plugin_name)                                               \
  static_assert(std::is_base_of_v<::aom::kinds::kind_token, Class>,                              \
                #Class " must derive the interface of kind '" #kind_token "'");                  \
  static_assert(std::is_default_constructible_v<Class>, #Class " must be default-constructible"); \
  namespace {                                                                                    \
  const ::aom::PluginDescriptor aom_descriptor_##Class = {                                       \
      ::aom::kDescriptorMagic,                                                                   \
      AOM_SDK_ABI_VERSION,                                                                       \
      sizeof(::aom::PluginDescriptor),                                                           \
      ::aom::kinds::kind_token::kKind,                                                           \
      plugin_name,                                                                               \
      AOM_PLUGIN_VERSION,                                                                        \
      Class::kSummary,                                                                           \
      &Class::parameters,                                                                        \
      []() -> ::aom::Plugin* { return new Class(); }};                                           \
  __attribute__((used, section("aom_plugins"))) const ::aom::PluginDescriptor* const             \
      aom_descriptor_entry_##Class = &aom_descriptor_##Class;                                    \
  }
