// Reader::checkImages: every frame's two PNG files looked at before a replay
// starts, so that a missing, foreign or cut-short image is refused by name at
// configure time instead of ending the run half way. Only the first 24 and
// the last 12 bytes of each file are read: the signature, the IHDR size and
// the IEND chunk that closes every complete PNG. Damage inside a file is
// found by libpng's own CRC checks when the frame is decoded.
#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>

#include <aom/errors.hpp>

#include "aom/recording/recording.hpp"

namespace aom::recording {
namespace {

std::uint32_t bigEndian(const unsigned char* bytes) {
  return std::uint32_t(bytes[0]) << 24 | std::uint32_t(bytes[1]) << 16 | std::uint32_t(bytes[2]) << 8 | bytes[3];
}

void checkPng(const std::string& file, int width, int height) {
  static constexpr std::array<unsigned char, 8> kSignature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr std::array<unsigned char, 12> kEnd{0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw Error("cannot read the image '" + file + "' (missing); the recording is incomplete");
  const auto size = std::streamoff(in.tellg());
  std::array<unsigned char, 24> head{};
  std::array<unsigned char, 12> tail{};
  if (size >= 36) {
    in.seekg(0);
    in.read(reinterpret_cast<char*>(head.data()), head.size());
    in.seekg(size - 12);
    in.read(reinterpret_cast<char*>(tail.data()), tail.size());
  }
  if (size < 36 || !in || !std::equal(kSignature.begin(), kSignature.end(), head.begin()))
    throw Error("'" + file + "' is not a PNG image; the recording is damaged");
  if (!std::equal(kEnd.begin(), kEnd.end(), tail.begin()))
    throw Error("'" + file + "' is cut short (no IEND chunk at its end); the recording is damaged");
  const std::uint32_t w = bigEndian(head.data() + 16), h = bigEndian(head.data() + 20);
  if (w != std::uint32_t(width) || h != std::uint32_t(height))
    throw Error("'" + file + "' is " + std::to_string(w) + " x " + std::to_string(h) + "; camera.yaml says " +
                std::to_string(width) + " x " + std::to_string(height));
}

}  // namespace

void Reader::checkImages() const {
  const Intrinsics& k = intrinsics();
  for (const FramePair& pair : pairs_) {
    checkPng(path(pair.rgb.file), k.width, k.height);
    checkPng(path(pair.depth.file), k.width, k.height);
  }
}

}  // namespace aom::recording
