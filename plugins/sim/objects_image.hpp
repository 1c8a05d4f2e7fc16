#pragma once
// Reading and writing Texture images. OpenCV stays inside objects_image.cpp so
// that callers (the mesh loader, tests, debugging tools) need no OpenCV headers.
#include <string>

#include "object_model.hpp"

namespace aom::sim {

/// Reads an image file (PNG, JPG, PPM, ... whatever OpenCV decodes) as 8-bit
/// RGB, row 0 at the top. Grey images become grey RGB, alpha is dropped.
/// Returns an empty Texture when the file cannot be decoded: the caller knows
/// which MTL or config named the file and builds the message.
Texture readTextureImage(const std::string& path);

/// Writes the texture; the format follows the extension (.png, .jpg, .ppm).
/// Returns false when OpenCV cannot write it (bad folder, unknown extension).
bool writeTextureImage(const Texture& texture, const std::string& path);

}  // namespace aom::sim
