#pragma once
// Contract checks shared by the kinds' public methods. A violation by the
// caller is an InvalidInputError; a violation by the plugin's result is an
// Error naming the instance and the plugin, so a broken plugin is found fast.
#include <sstream>
#include <string>

#include "context.hpp"
#include "errors.hpp"
#include "types.hpp"

namespace aom::detail {

inline std::string who(Context& context) {
  return "instance '" + context.instanceId() + "' (plugin " + context.pluginName() + ")";
}

inline void requireInput(bool ok, Context& context, const std::string& what) {
  if (!ok) throw InvalidInputError(who(context) + ": " + what);
}

inline void requireResult(bool ok, Context& context, const std::string& what) {
  if (!ok) throw Error(who(context) + " broke its contract: " + what);
}

inline void checkCloud(const PointCloud& cloud, Context& context, const char* name) {
  requireInput(cloud.consistent(), context,
               std::string(name) + ": optional channels (rgb, normals, pixel) must be empty or as long as xyz (" +
                   std::to_string(cloud.size()) + " points)");
}

inline void checkFrame(const RgbdFrame& frame, Context& context, bool produced) {
  const std::size_t n = frame.intrinsics.pixelCount();
  const bool ok = frame.intrinsics.width > 0 && frame.intrinsics.height > 0 && frame.rgb.size() == 3 * n &&
                  frame.depth.size() == n && isRigid(frame.T_W_C, 1e-4);
  std::ostringstream what;
  what << "frame must have width, height > 0, rgb of 3*w*h bytes, depth of w*h values and a rigid T_W_C; got "
       << frame.intrinsics.width << "x" << frame.intrinsics.height << ", rgb " << frame.rgb.size() << ", depth "
       << frame.depth.size();
  if (produced) requireResult(ok, context, what.str());
  else requireInput(ok, context, what.str());
}

inline void checkFeasibility(const Feasibility& result, Context& context) {
  requireResult(result.score >= 0.0 && result.score <= 1.0 && (result.feasible || result.score == 0.0), context,
                "score must be in [0, 1] and 0 when not feasible; got " + std::to_string(result.score));
}

}  // namespace aom::detail
