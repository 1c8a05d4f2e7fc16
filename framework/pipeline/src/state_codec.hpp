#pragma once
// Binary encoding of the pipeline's records for checkpoints (checkpoint.hpp).
// Each record's fields are listed once, in its `fields(archive, record)`:
// Saving writes them in that order, Loading reads them back in the same
// order, so save and restore cannot drift apart. A format change bumps
// kCheckpointFormat so that an old checkpoint is refused by name.
#include <cstddef>
#include <cstring>
#include <optional>
#include <type_traits>
#include <vector>

#include <aom/state.hpp>
#include <aom/types.hpp>

#include "aom/pipeline/pipeline.hpp"

namespace aom::pipeline::codec {

constexpr std::uint32_t kCheckpointFormat = 5;  // 2: LoopRecord::inter_loop_levelled_mm; 3: quality loops written; 4: the stance start of the loop in progress; 5: run hash and CRC-32 in every file

/// Enables a `fields` overload for `Record` and for `const Record`.
template <class Given, class Record>
using IfRecord = std::enable_if_t<std::is_same_v<std::remove_const_t<Given>, Record>>;

template <class A, class P> IfRecord<P, PointCloud> fields(A& a, P& c) { a(c.xyz, c.rgb, c.normals, c.pixel); }
template <class A, class F> IfRecord<F, RgbdFrame> fields(A& a, F& f) {
  a(f.intrinsics, f.rgb, f.depth, f.T_W_C, f.stamp, f.index);
}
template <class A, class S> IfRecord<S, Segmentation> fields(A& a, S& s) {
  a(s.found, s.reason, s.object_W, s.mask.width, s.mask.height, s.mask.data, s.centroid_W);
}
template <class A, class P> IfRecord<P, PushAction> fields(A& a, P& p) {
  a(p.contact_W, p.direction_W, p.distance, p.object_top);
}
template <class A, class H> IfRecord<H, PushHistory> fields(A& a, H& h) {
  a(h.previous, h.last_motion_W, h.last_rotation_rad, h.loop, h.step, h.last_failure);
}
template <class A, class E> IfRecord<E, LoopEdge> fields(A& a, E& e) {
  a(e.from, e.to, e.T_from_to, e.information, e.correspondences);
}
/// A frame's header only (poses, fitness); its points go to their own file (framePoints).
template <class A, class F> IfRecord<F, FrameRecord> fields(A& a, F& f) {
  a(f.loop, f.index, f.frame_index, f.camera_W, f.T_L_odometry, f.T_L, f.fitness, f.yaw_deg);
}
template <class A, class F> IfRecord<F, FrameRecord> framePoints(A& a, F& f) { a(f.object_W, f.surroundings_W); }
template <class A, class F> IfRecord<F, Feasibility> fields(A& a, F& f) { a(f.feasible, f.score, f.reason); }
template <class A, class C> IfRecord<C, planning::CandidateEvaluation> fields(A& a, C& c) {
  auto& f = c.factors;
  a(f.task, f.overlap_voxels, f.new_surface_voxels, f.occupied_voxels_total, f.ocplane_voxels_total, f.quality);
  a(f.grasp, f.stability, f.pushability, f.motion.reachable, f.motion.path_cost, f.motion.reason);
  a(c.theta, c.hits, c.views);
}
template <class A, class S> IfRecord<S, LoopSolution> fields(A& a, S& s) {
  a(s.poses, s.iterations, s.converged, s.initial_error, s.final_error);
}
/// A loop with its frames' headers.
template <class A, class R> IfRecord<R, LoopRecord> fields(A& a, R& r) {
  a(r.loop, r.frames, r.solution);
  a(r.closure_before_deg, r.closure_before_mm, r.closure_after_deg, r.closure_after_mm, r.turned_deg, r.pushes);
  a(r.T_M_L, r.inter_loop_global, r.inter_loop_fitness, r.inter_loop_levelled_mm);
  a(r.obb.T_W_B, r.obb.extents, r.map_dims, r.counts, r.candidates);
  a(r.chosen_task, r.chosen_theta, r.support_change);
}

template <class A, class T, class = void>
struct HasFields : std::false_type {};
template <class A, class T>
struct HasFields<A, T, std::void_t<decltype(fields(std::declval<A&>(), std::declval<T&>()))>> : std::true_type {};

/// A vector whose items are written one by one (a record, a pose), after its count.
template <class A, class T>
constexpr bool kItemwise = HasFields<A, T>::value || std::is_same_v<std::remove_const_t<T>, Pose3>;

class Saving {
 public:
  static constexpr bool kLoading = false;
  explicit Saving(StateWriter& out) : out_(out) {}
  template <class... T>
  void operator()(const T&... values) {
    (one(values), ...);
  }

 private:
  template <class T>
  void one(const T& value) {
    if constexpr (HasFields<Saving, const T>::value)
      fields(*this, value);
    else
      out_.put(value);
  }
  void one(const Pose3& pose) { out_.put(Eigen::Matrix4d(pose.matrix())); }
  template <class T>
  void one(const std::optional<T>& value) {
    out_.put(value.has_value());
    if (value) one(*value);
  }
  template <class T, class Allocator>
  void one(const std::vector<T, Allocator>& items) {
    if constexpr (kItemwise<Saving, const T>) {
      out_.put(std::uint64_t(items.size()));
      for (const T& item : items) one(item);
    } else {
      out_.put(items);
    }
  }

  StateWriter& out_;
};

class Loading {
 public:
  static constexpr bool kLoading = true;
  explicit Loading(StateReader& in) : in_(in) {}
  template <class... T>
  void operator()(T&... values) {
    (one(values), ...);
  }

 private:
  template <class T>
  void one(T& value) {
    if constexpr (HasFields<Loading, T>::value)
      fields(*this, value);
    else
      in_.get(value);
  }
  void one(Pose3& pose) {
    Eigen::Matrix4d m;
    in_.get(m);
    pose.matrix() = m;
  }
  template <class T>
  void one(std::optional<T>& value) {
    value.reset();
    if (in_.read<bool>()) one(value.emplace());
  }
  template <class T, class Allocator>
  void one(std::vector<T, Allocator>& items) {
    if constexpr (kItemwise<Loading, T>) {
      const auto count = in_.read<std::uint64_t>();
      if (count > in_.remaining()) in_.corrupt();  // every item takes at least one byte
      items.resize(std::size_t(count));
      for (T& item : items) one(item);
    } else {
      in_.get(items);
    }
  }
  /// Written as its bytes (two ObbSide and a bool); read back checked, since a
  /// side beyond -Z would index past toString's names and a bool byte other
  /// than 0 or 1 is not a bool.
  void one(SupportTask& task) {
    static_assert(sizeof(SupportTask) == 3, "SupportTask is written as 3 bytes: approach, support, tip");
    std::uint8_t bytes[sizeof(SupportTask)];
    in_.getBytes(bytes, sizeof bytes);
    const auto side = [](std::uint8_t b) { return b <= std::uint8_t(ObbSide::NegZ); };
    if (!side(bytes[offsetof(SupportTask, approach)]) || !side(bytes[offsetof(SupportTask, support)]) ||
        bytes[offsetof(SupportTask, tip)] > 1)
      in_.corrupt();
    std::memcpy(static_cast<void*>(&task), bytes, sizeof bytes);
  }

  StateReader& in_;
};

template <class T>
void put(StateWriter& out, const T& value) {
  Saving archive(out);
  archive(value);
}
template <class T>
void get(StateReader& in, T& value) {
  Loading archive(in);
  archive(value);
}
inline void putPoints(StateWriter& out, const FrameRecord& frame) {
  Saving archive(out);
  framePoints(archive, frame);
}
inline void getPoints(StateReader& in, FrameRecord& frame) {
  Loading archive(in);
  framePoints(archive, frame);
}

}  // namespace aom::pipeline::codec
