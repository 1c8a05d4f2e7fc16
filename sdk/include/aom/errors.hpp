#pragma once
// Exceptions thrown across the SDK. Every message names what was wrong, the
// value seen, the rule broken and how to fix it.
#include <stdexcept>
#include <string>

// Exceptions cross library boundaries (plugin throws, host catches): their
// type info must be visible so that matching by name works across libraries.
#define AOM_SDK_VISIBLE __attribute__((visibility("default")))

namespace aom {

/// Base of every aom exception.
class AOM_SDK_VISIBLE Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A configuration value breaks a rule (thrown by plugins from onConfigure
/// when a rule spans several keys; single-key rules are in the schema).
class AOM_SDK_VISIBLE ConfigError : public Error {
 public:
  ConfigError(std::string key, const std::string& message)
      : Error(key.empty() ? message : key + ": " + message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

/// A plugin library cannot be used (ABI mismatch, no descriptor, bad schema).
class AOM_SDK_VISIBLE PluginLoadError : public Error {
 public:
  using Error::Error;
};

/// An argument handed to a plugin method breaks the method's contract.
class AOM_SDK_VISIBLE InvalidInputError : public Error {
 public:
  using Error::Error;
};

/// A device (camera, robot) is absent or failed.
class AOM_SDK_VISIBLE DeviceError : public Error {
 public:
  using Error::Error;
};

}  // namespace aom
