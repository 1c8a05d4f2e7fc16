#pragma once
// The folder of one run: resolved config, plugin versions, command and log.
#include <filesystem>
#include <optional>
#include <string>

#include "aom/core/config.hpp"

namespace aom::core {

/// Creates `out` (must not exist or be empty) or, without it,
/// ROOT/NAME-YYYYmmdd-HHMMSS (with -2, -3... when taken). Throws aom::Error
/// naming the folder when it cannot be created.
std::filesystem::path createRunDirectory(const ResolvedConfig& config, const std::optional<std::string>& out);

/// Writes config.yaml (resolved), versions.yaml and command.txt.
void writeRunRecord(const std::filesystem::path& directory, const ResolvedConfig& config, const std::string& command_line);

}  // namespace aom::core
