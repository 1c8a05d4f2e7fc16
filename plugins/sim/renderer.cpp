#include "renderer.hpp"

#include <embree3/rtcore.h>

#include <aom/errors.hpp>

namespace aom::sim {

namespace {

struct Item {
  RenderMesh mesh;
  std::shared_ptr<const Texture> texture;
  Rgb color;
  RTCScene scene = nullptr;
  RTCGeometry instance = nullptr;
  Eigen::Matrix3d R_W_M = Eigen::Matrix3d::Identity();
};

Rgb mix(const Rgb& a, const Rgb& b, const Rgb& c, double wa, double wb, double wc) {
  return {std::uint8_t(std::lround(wa * a.r + wb * b.r + wc * c.r)), std::uint8_t(std::lround(wa * a.g + wb * b.g + wc * c.g)),
          std::uint8_t(std::lround(wa * a.b + wb * b.b + wc * c.b))};
}

}  // namespace

struct Renderer::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<Item> items;

  Impl() {
    device = rtcNewDevice("threads=1");  // one core: determinism and a fair benchmark
    if (device == nullptr) throw Error("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    top = rtcNewScene(device);
    rtcSetSceneFlags(top, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(top, RTC_BUILD_QUALITY_LOW);
  }
  ~Impl() {
    for (auto& item : items) {
      rtcReleaseGeometry(item.instance);
      rtcReleaseScene(item.scene);
    }
    rtcReleaseScene(top);
    rtcReleaseDevice(device);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

int Renderer::add(const RenderMesh& mesh, std::shared_ptr<const Texture> texture, Rgb color) {
  if (mesh.faces.empty()) throw Error("renderer: a mesh without faces cannot be drawn");
  Item item{mesh, std::move(texture), color};
  item.scene = rtcNewScene(impl_->device);
  RTCGeometry geometry = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.positions.size()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    for (int c = 0; c < 3; ++c) vertices[3 * i + c] = mesh.positions[i][c];
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.faces.size()));
  for (std::size_t i = 0; i < mesh.faces.size(); ++i)
    for (int c = 0; c < 3; ++c) indices[3 * i + c] = unsigned(mesh.faces[i][c]);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(item.scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(item.scene);

  item.instance = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(item.instance, item.scene);
  const int handle = int(impl_->items.size());
  rtcAttachGeometryByID(impl_->top, item.instance, unsigned(handle));
  impl_->items.push_back(std::move(item));
  setPose(handle, Pose3::Identity());
  return handle;
}

void Renderer::setPose(int handle, const Pose3& T_W_M) {
  Item& item = impl_->items.at(std::size_t(handle));
  const Eigen::Matrix4f m = T_W_M.matrix().cast<float>();
  rtcSetGeometryTransform(item.instance, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, m.data());
  rtcCommitGeometry(item.instance);
  item.R_W_M = T_W_M.linear();
}

void Renderer::commit() { rtcCommitScene(impl_->top); }

namespace {

/// Fills a hit from Embree's answer: normal in the table frame facing the
/// viewer, albedo from texture, vertex colours or the flat colour.
Renderer::Hit makeHit(const Item& item, int handle, float t, const Eigen::Vector3d& ng, unsigned prim, float u, float v,
                      const Eigen::Vector3d& direction) {
  Renderer::Hit hit;
  hit.handle = handle;
  hit.t = t;
  Eigen::Vector3d normal = item.R_W_M * ng.normalized();  // Embree reports Ng in the instance's own frame
  if (normal.dot(direction) > 0.0) normal = -normal;      // two-sided: face the viewer
  hit.normal_W = normal;
  const auto& face = item.mesh.faces[prim];
  const double b1 = u, b2 = v, b0 = 1.0 - b1 - b2;
  if (item.texture && !item.texture->empty() && !item.mesh.uvs.empty()) {
    const Eigen::Vector2f uv = float(b0) * item.mesh.uvs[face[0]] + float(b1) * item.mesh.uvs[face[1]] +
                               float(b2) * item.mesh.uvs[face[2]];
    hit.albedo = item.texture->sample(uv.x(), uv.y());
  } else if (!item.mesh.colors.empty()) {
    hit.albedo = mix(item.mesh.colors[face[0]], item.mesh.colors[face[1]], item.mesh.colors[face[2]], b0, b1, b2);
  } else {
    hit.albedo = item.color;
  }
  return hit;
}

}  // namespace

void Renderer::castPacket(const Eigen::Vector3d& origin, const Eigen::Vector3f* directions, int count, Hit* hits) const {
  alignas(64) RTCRayHit16 packet;
  alignas(64) int valid[kPacket];
  for (int i = 0; i < kPacket; ++i) {
    valid[i] = i < count ? -1 : 0;
    const Eigen::Vector3f d = i < count ? directions[i] : Eigen::Vector3f::UnitZ();
    packet.ray.org_x[i] = float(origin.x());
    packet.ray.org_y[i] = float(origin.y());
    packet.ray.org_z[i] = float(origin.z());
    packet.ray.dir_x[i] = d.x();
    packet.ray.dir_y[i] = d.y();
    packet.ray.dir_z[i] = d.z();
    packet.ray.tnear[i] = 0.0f;
    packet.ray.tfar[i] = std::numeric_limits<float>::infinity();
    packet.ray.mask[i] = 0xFFFFFFFFu;
    packet.ray.time[i] = 0.0f;
    packet.ray.flags[i] = 0;
    packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect16(valid, impl_->top, &context, &packet);
  for (int i = 0; i < count; ++i) {
    const unsigned instance = packet.hit.instID[0][i];
    if (instance == RTC_INVALID_GEOMETRY_ID) {
      hits[i] = Hit{};
      continue;
    }
    hits[i] = makeHit(impl_->items[instance], int(instance), packet.ray.tfar[i],
                      Eigen::Vector3d(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]), packet.hit.primID[i],
                      packet.hit.u[i], packet.hit.v[i], directions[i].cast<double>());
  }
}

Renderer::Hit Renderer::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  RTCRayHit ray{};
  ray.ray.org_x = float(origin.x());
  ray.ray.org_y = float(origin.y());
  ray.ray.org_z = float(origin.z());
  ray.ray.dir_x = float(direction.x());
  ray.ray.dir_y = float(direction.y());
  ray.ray.dir_z = float(direction.z());
  ray.ray.tnear = 0.0f;
  ray.ray.tfar = std::numeric_limits<float>::infinity();
  ray.ray.mask = 0xFFFFFFFFu;
  ray.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  ray.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(impl_->top, &context, &ray);

  if (ray.hit.instID[0] == RTC_INVALID_GEOMETRY_ID) return Hit{};
  return makeHit(impl_->items[ray.hit.instID[0]], int(ray.hit.instID[0]), ray.ray.tfar,
                 Eigen::Vector3d(ray.hit.Ng_x, ray.hit.Ng_y, ray.hit.Ng_z), ray.hit.primID, ray.hit.u, ray.hit.v, direction);
}

}  // namespace aom::sim
