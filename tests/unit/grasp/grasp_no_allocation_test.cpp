// The selector's own code, and the scene clearance it queries, do not allocate after
// construction: this binary links the shared counting allocator (every form of the global operator
// new and delete) and counts allocations and frees over sliced and whole selections in the lab
// scene (after one warm-up selection). FCL's mesh distance does allocate: the second test shows
// that it is the only thing that does. NLopt is used through its C API: the counter sees its C
// work arrays (malloc) too; they are counted apart, printed and bounded (docs/grasp.md). A control
// allocation proves the counter works.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "lab_clearance.hpp"
#include "labmm/core/robot/split_mix_rng.hpp"
#include "labmm/planners/grasp/grasp_selector.hpp"
#include "labmm/test/counting_allocator.hpp"
#include "labmm/test/test_options.hpp"

namespace robot = labmm::core::robot;
namespace grasp = labmm::planners::grasp;

namespace {
std::int64_t events() {
  return labmm::test::allocation_count() + labmm::test::deallocation_count();
}
// The C allocator's share: NLopt's C API mallocs COBYLA's work arrays in every nlopt_optimize.
std::int64_t c_events() {
  return labmm::test::c_allocation_count() + labmm::test::c_deallocation_count();
}
// Through operator new/delete: labmm's own code (and FCL's), which must allocate nothing.
std::int64_t cxx_events() {
  return events() - c_events();
}
// NLopt's mallocs + frees per selection may not exceed this: COBYLA's work arrays are a few per
// local run (measured 65 mallocs per sliced selection, 21 per whole one); one per evaluation
// (about 207 a selection) would be a regression.
constexpr std::int64_t kMaxNloptEventsPerSelection = 160;
// The control allocation escapes through here, so the compiler cannot drop the new/delete pair.
void* volatile g_sink = nullptr;
}  // namespace

namespace {
// The lab scene without its meshes (the flask): boxes only, so no query reaches FCL.
labmm::planners::collision::Scene boxes_only() {
  labmm::planners::collision::Scene s = labmm::planners::collision::default_lab_scene();
  std::erase_if(s.objects, [](const labmm::planners::collision::SceneObject& o) {
    return o.kind != labmm::planners::collision::SceneObject::Kind::kBox;
  });
  return s;
}

grasp::GraspRequest table_request(robot::SplitMixRng& rng, const grasp::GraspFamily& family,
                                  const robot::Joints* q, double x_max) {
  grasp::GraspRequest r;
  r.T_base_object = robot::Pose::Identity();
  r.T_base_object.translation() =
      Eigen::Vector3d(rng.uniform(0.55, x_max), rng.uniform(-0.35, 0.3), 0.33);
  r.families = &family;
  r.family_count = 1;
  r.q_current_rad = q;
  return r;
}
}  // namespace

TEST(GraspSelector, StepDoesNotAllocate) {
  // Objects anywhere on the table in front, beside the balance and the hotplate too (their
  // boxes exercise the narrow phase).
  labmm::test::LabClearance lab(boxes_only());
  const robot::ArmFrames frames;
  const grasp::GraspFamily family = grasp::define_grasp(0.01, 0.05, 0.10);
  grasp::GraspSelector selector(lab.model, frames, &lab.clearance);
  robot::SplitMixRng rng(labmm::test::seed());
  robot::Joints q = selector.select(table_request(rng, family, nullptr, 0.85)).score.q_rad;

  lab.clearance.reset_stats();
  const std::int64_t before = cxx_events();
  const std::int64_t c_before = c_events();
  int ok = 0;
  const auto cases = labmm::test::case_count(20);
  for (std::uint64_t i = 0; i < cases; ++i) {
    grasp::GraspRequest r = table_request(rng, family, &q, 0.85);
    r.follow = (i % 2) == 1;
    if (!selector.start(r)) break;
    while (selector.step(17) == grasp::StepResult::kWorking) {
    }
    ok += selector.result().ok() ? 1 : 0;
    if (selector.result().ok()) q = selector.result().score.q_rad;
  }
  const std::int64_t during = cxx_events() - before;
  const std::int64_t c_during = c_events() - c_before;
  std::printf("%llu sliced selections: %lld operator new/delete, %lld C mallocs + frees (NLopt)\n",
              static_cast<unsigned long long>(cases), static_cast<long long>(during),
              static_cast<long long>(c_during));
  EXPECT_EQ(during, 0);
  EXPECT_LE(c_during, kMaxNloptEventsPerSelection * static_cast<std::int64_t>(cases));
  EXPECT_GT(ok, 0);
  EXPECT_GT(lab.clearance.stats().object_tests, 0U);  // the narrow phase really ran

  // Control: an allocation inside a window is counted.
  const std::int64_t control = events();
  auto p = std::make_unique<int>(3);
  g_sink = p.get();
  EXPECT_GT(events() - control, 0);
  EXPECT_EQ(*p, 3);
}

TEST(GraspSelector, OnlyFclMeshDistancesAllocate) {
  // The full lab scene, objects up to the flask: a selection allocates exactly when one of its
  // clearance queries reached the flask's FCL mesh (fcl::distance allocates its bound vertices
  // and GJK objects); every other selection allocates nothing.
  labmm::test::LabClearance lab;
  const robot::ArmFrames frames;
  const grasp::GraspFamily family = grasp::define_grasp(0.01, 0.05, 0.10);
  grasp::GraspSelector selector(lab.model, frames, &lab.clearance);
  robot::SplitMixRng rng(labmm::test::seed() + 1);
  selector.select(table_request(rng, family, nullptr, 0.85));
  int with_mesh = 0;
  int without_mesh = 0;
  std::int64_t mesh_events = 0;
  std::int64_t c_total = 0;
  std::uint64_t mesh_tests = 0;
  const auto cases = labmm::test::case_count(20);
  for (std::uint64_t i = 0; i < cases; ++i) {
    const grasp::GraspRequest r = table_request(rng, family, nullptr, 0.85);
    const std::uint64_t m0 = lab.clearance.stats().mesh_tests;
    const std::int64_t e0 = cxx_events();
    const std::int64_t c0 = c_events();
    selector.select(r);
    const std::int64_t e = cxx_events() - e0;
    c_total += c_events() - c0;
    const std::uint64_t m = lab.clearance.stats().mesh_tests - m0;
    if (m == 0) {
      ++without_mesh;
      EXPECT_EQ(e, 0) << "selection " << i << " allocated without reaching a mesh";
    } else {
      ++with_mesh;
      mesh_events += e;
      mesh_tests += m;
    }
  }
  EXPECT_GT(without_mesh, 0);
  std::printf("C allocator (NLopt): %.1f mallocs + frees per whole selection\n",
              static_cast<double>(c_total) / static_cast<double>(cases));
  EXPECT_LE(c_total, kMaxNloptEventsPerSelection * static_cast<std::int64_t>(cases));
  if (with_mesh > 0) {
    std::printf(
        "FCL: %d of %d selections reached the flask, %.1f mesh tests each, %.1f "
        "allocations + frees per mesh test\n",
        with_mesh, with_mesh + without_mesh, static_cast<double>(mesh_tests) / with_mesh,
        static_cast<double>(mesh_events) / static_cast<double>(mesh_tests));
  }
}
