#include "labmm/planners/collision/collision_world.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "fcl_shapes.hpp"
#include "labmm/planners/collision/primitive_distance.hpp"

namespace labmm::planners::collision {

namespace {

struct Entry {
  std::string name;
  SceneObject::Kind kind = SceneObject::Kind::kBox;
  Aabb aabb;
  Eigen::Matrix3d R_box_world = Eigen::Matrix3d::Identity();  // boxes: world -> box frame
  Eigen::Vector3d p_world_box = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> mesh;  // meshes
  fcl::Transform3d T_world_mesh = fcl::Transform3d::Identity();
};

Aabb box_aabb(const Eigen::Isometry3d& T, const Eigen::Vector3d& h) {
  // The world extent of an oriented box: |R|·h around its centre.
  const Eigen::Vector3d e = T.linear().cwiseAbs() * h;
  return {T.translation() - e, T.translation() + e};
}

}  // namespace

struct CollisionWorld::Impl {
  std::vector<Entry> entries;
};

CollisionWorld::CollisionWorld(const Scene& scene) : impl_(std::make_unique<Impl>()) {
  impl_->entries.reserve(scene.objects.size());
  for (const SceneObject& obj : scene.objects) {
    Entry e;
    e.name = obj.name;
    e.kind = obj.kind;
    if (obj.kind == SceneObject::Kind::kBox) {
      e.aabb = box_aabb(obj.pose, obj.half_extents_m);
      e.R_box_world = obj.pose.linear().transpose();
      e.p_world_box = obj.pose.translation();
      e.half_extents = obj.half_extents_m;
    } else {
      auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      std::vector<fcl::Vector3d> points(obj.vertices_m.begin(), obj.vertices_m.end());
      std::vector<fcl::Triangle> triangles;
      triangles.reserve(obj.triangles.size());
      for (const auto& t : obj.triangles) {
        triangles.emplace_back(t[0], t[1], t[2]);
      }
      model->beginModel();
      model->addSubModel(points, triangles);
      model->endModel();
      e.mesh = model;
      e.T_world_mesh = fcl::Transform3d(obj.pose);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d hi = -lo;
      for (const Eigen::Vector3d& v : obj.vertices_m) {
        const Eigen::Vector3d w = obj.pose * v;
        lo = lo.cwiseMin(w);
        hi = hi.cwiseMax(w);
      }
      e.aabb = {lo, hi};
    }
    impl_->entries.push_back(std::move(e));
  }
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

bool CollisionWorld::capsule_collides(const Capsule& capsule, double margin_m) const {
  ++stats_.capsule_queries;
  const Aabb box = aabb_of(capsule, margin_m);
  const double reach = capsule.radius_m + margin_m;
  for (const Entry& e : impl_->entries) {
    ++stats_.aabb_tests;
    if (!box.overlaps(e.aabb)) {
      continue;
    }
    if (e.kind == SceneObject::Kind::kBox) {
      ++stats_.narrow_box;
      const double d =
          segment_box_distance_local(e.R_box_world * (capsule.a - e.p_world_box),
                                     e.R_box_world * (capsule.b - e.p_world_box), e.half_extents);
      if (d <= reach) {
        return true;
      }
    } else {
      ++stats_.narrow_mesh;
      const fcl::Capsuled cap = detail::capsule_shape(capsule, margin_m);
      fcl::CollisionResultd result;
      fcl::collide(&cap, detail::capsule_transform(capsule), e.mesh.get(), e.T_world_mesh,
                   detail::collision_request(), result);
      if (result.isCollision()) {
        return true;
      }
    }
  }
  return false;
}

double CollisionWorld::capsule_distance(const Capsule& capsule, int* nearest) const {
  double best = std::numeric_limits<double>::infinity();
  int best_index = -1;
  for (int i = 0; i < static_cast<int>(impl_->entries.size()); ++i) {
    const Entry& e = impl_->entries[static_cast<std::size_t>(i)];
    double d = 0.0;
    if (e.kind == SceneObject::Kind::kBox) {
      d = segment_box_distance_local(e.R_box_world * (capsule.a - e.p_world_box),
                                     e.R_box_world * (capsule.b - e.p_world_box), e.half_extents) -
          capsule.radius_m;
    } else {
      const fcl::Capsuled cap = detail::capsule_shape(capsule, 0.0);
      fcl::DistanceResultd result;
      fcl::distance(&cap, detail::capsule_transform(capsule), e.mesh.get(), e.T_world_mesh,
                    detail::distance_request(), result);
      d = result.min_distance;
    }
    d = std::max(d, 0.0);
    if (d < best) {
      best = d;
      best_index = i;
    }
  }
  if (nearest != nullptr) {
    *nearest = best_index;
  }
  return best;
}

int CollisionWorld::object_count() const {
  return static_cast<int>(impl_->entries.size());
}

const std::string& CollisionWorld::object_name(int index) const {
  return impl_->entries.at(static_cast<std::size_t>(index)).name;
}

const Aabb& CollisionWorld::object_aabb(int index) const {
  return impl_->entries.at(static_cast<std::size_t>(index)).aabb;
}

}  // namespace labmm::planners::collision
