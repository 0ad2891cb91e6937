// bench_plane_renderer: FastPlaneRenderer as the wrist camera runs it (gain, vignetting and bias
// left to the noise pass) on three views of the cell: bench_sim's (the start pose, 60 frames in),
// a near view (the cover magnified, ~0.25 m) and a far one (~0.8 m). Renders the three in turn, so
// the machine's load hits each alike; prints each view's median and a digest of its frame (the
// bytes of colour, id, depth_mm and the true depth) so two builds can be checked for the same
// pictures. Times are the thread's CPU time. Usage: bench_plane_renderer [--frames N]
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

#include <opencv2/core.hpp>

#include "../../unit/sim/look_at.hpp"
#include "../../unit/sim/sim_test_views.hpp"
#include "labmm/core/runtime/fnv1a_hasher.hpp"
#include "labmm/drivers/sim/world/cell_geometry.hpp"
#include "labmm/drivers/sim/world/fast_plane_renderer.hpp"
#include "labmm/drivers/sim/world/sim_cell.hpp"
#include "labmm/drivers/sim/world/wrist_camera.hpp"

namespace {

namespace sw = labmm::drivers::sim::world;
namespace v = labmm::core::vision;

// The thread's CPU time (ms): on the shared 2-core machine, time spent preempted is not the
// renderer's.
double thread_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return x.empty() ? 0.0 : x[x.size() / 2];
}

void add_mat(labmm::core::runtime::Fnv1aHasher& h, const cv::Mat& m) {
  for (int y = 0; y < m.rows; ++y) {
    h.add_bytes(m.ptr<std::uint8_t>(y), m.cols * m.elemSize());
  }
}

std::uint64_t digest(const v::RenderedFrame& f) {
  labmm::core::runtime::Fnv1aHasher h;
  add_mat(h, f.colour);
  add_mat(h, f.id);
  add_mat(h, f.depth_mm);
  add_mat(h, f.depth_true_m);
  return h.value();
}

// A wrist-camera view from `eye_offset` above the book, looking at it.
v::RenderScene view_from(const sw::Scenario& s, const Eigen::Vector3d& eye_offset, double roll) {
  const sw::CellGeometry g(s);
  sw::WristCamera cam(s, g, 7);
  sw::WristCamera::Pose p;
  p.world_T_object = labmm::test::sim::resting_cover_pose(s);
  const Eigen::Vector3d target = p.world_T_object.translation();
  p.world_T_camera = labmm::test::sim::look_at(target + eye_offset, target, roll);
  p.world_T_tcp = p.world_T_camera;
  p.world_T_tcp.translation() += p.world_T_camera.linear() * Eigen::Vector3d(0.0, 0.03, 0.12);
  p.finger_opening_m = 0.05;
  p.t_s = 0.0;
  cam.capture(p, 0);
  return cam.source().view();  // the planes' textures are shared cv::Mats: they outlive cam
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 101;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--frames") == 0) frames = std::atoi(argv[i + 1]);
  }
  cv::setNumThreads(1);
  sw::Scenario s;
  std::vector<v::RenderScene> views;
  {
    sw::SimCell cell(s, 7);
    for (int i = 0; i < 60; ++i) {
      cell.step_to(cell.world_ns() + 33'000'000);
      labmm::core::runtime::RgbdFrame image;
      (void)cell.camera().try_next(image);
    }
    views.push_back(cell.synthetic_camera().view());
  }
  views.push_back(view_from(s, Eigen::Vector3d(-0.05, 0.02, 0.25), 0.3));
  views.push_back(view_from(s, Eigen::Vector3d(-0.30, 0.10, 0.75), -0.2));
  const char* names[] = {"bench_view", "near", "far"};

  sw::FastPlaneRenderer fast;
  fast.set_gain_in_post_process(true);
  std::vector<v::RenderedFrame> out(views.size());
  std::vector<std::vector<double>> ms(views.size());
  for (int f = 0; f < frames; ++f) {
    for (std::size_t k = 0; k < views.size(); ++k) {
      const double t0 = thread_ms();
      fast.render(views[k], out[k]);
      ms[k].push_back(thread_ms() - t0);
    }
  }
  for (std::size_t k = 0; k < views.size(); ++k) {
    std::fprintf(stderr, "%s digest %016llx\n", names[k],
                 static_cast<unsigned long long>(digest(out[k])));
  }
  for (std::size_t k = 0; k < views.size(); ++k) {
    std::printf("RESULT plane_renderer_%s_ms_p50 %.3f ms\n", names[k], median(ms[k]));
  }
  return 0;
}
