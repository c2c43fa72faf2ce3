// `declutter bench render`: the synthetic Kinect's cost per 640 x 480 frame, stage by stage, next to a
// bare MuJoCo render loop on the same model in the same run.

#include <GL/osmesa.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"
#include "common/stats.h"
#include "perception/cloud.h"
#include "sim/kinect.h"
#include "sim/kinect_noise.h"
#include "sim/world.h"
#include "tools/cli.h"

namespace declutter::tools {
namespace {

constexpr const char* kHelp =
    "usage: declutter bench render [--frames N] [--seed S]\n"
    "\n"
    "Times the synthetic Kinect per 640 x 480 frame on a fixed 10-object scene (5 boxes, 5 cylinders on\n"
    "the table of models/world.json, arm at home), and prints median, p10 and p90 in milliseconds:\n"
    "  bare   mjv_updateScene + mjr_render + mjr_readPixels (depth only) through MuJoCo's own model\n"
    "         camera, in a separate OSMesa context with the same render settings (no multisampling,\n"
    "         shadows, reflections or skybox); interleaved frame by frame with (a)\n"
    "  (a)    OffscreenRenderer::RenderDepth: render + read-back + metric depth    target: within 10% of bare\n"
    "  (b)    ApplyKinectNoise, full model incl. the shadow test                     target: <= 10 ms\n"
    "         (the projector's depth render is timed on its own line, as are RGB and the label pass)\n"
    "  (c)    ToPointCloud, organised, base frame, PointXYZ                          target: <= 5 ms\n"
    "\n"
    "options:\n"
    "  --frames N   frames per stage (default 100)\n"
    "  --seed S     noise seed (default 0)\n"
    "\n"
    "example:\n"
    "  declutter bench render --frames 100\n";

using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

/// CPU time of the calling thread [ms]: what a single-threaded stage costs even when other processes
/// compete for the cores (the wall-clock columns include their time slices).
double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}

/// 10 objects on a 4 x 3 grid (two cells empty) in the middle of the table, boxes and cylinders alternating.
sim::Scene BenchScene() {
  sim::Scene scene;
  scene.name = "bench_render_10";
  scene.world = DefaultWorldSpec();
  const TableSpec& t = scene.world.table;
  int id = 0;
  for (int row = 0; row < 3 && id < 10; ++row) {
    for (int col = 0; col < 4 && id < 10; ++col) {
      if (row == 1 && (col == 1 || col == 2) && id < 8) continue;  // a gap in the middle
      sim::SceneObject o;
      o.id = ObjectId(id);
      const double x = t.center_m.x() - 0.18 + 0.12 * row;
      const double y = t.center_m.y() - 0.27 + 0.18 * col;
      if (id % 2 == 0) {
        o.shape = sim::ShapeType::kBox;
        o.size_m = Eigen::Vector3d(0.05 + 0.005 * id, 0.04 + 0.004 * id, 0.04 + 0.006 * id);
        o.position_m = Eigen::Vector3d(x, y, t.top_z_m + 0.5 * o.size_m.z());
        o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * id, Eigen::Vector3d::UnitZ()));
      } else {
        o.shape = sim::ShapeType::kCylinder;
        o.radius_m = 0.025 + 0.002 * id;
        o.height_m = 0.06 + 0.01 * id;
        o.position_m = Eigen::Vector3d(x, y, t.top_z_m + 0.5 * o.height_m);
      }
      o.rgba = Eigen::Vector4d(0.2 + 0.07 * id, 0.8 - 0.06 * id, 0.4, 1.0);
      scene.objects.push_back(o);
      ++id;
    }
  }
  return scene;
}

/// MuJoCo's own render loop, nothing of ours: its own OSMesa context and mjrContext, the model camera.
class BareLoop {
 public:
  explicit BareLoop(const mjModel* m) : m_(m) {
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
    if (!ctx_) throw Error("bench render: OSMesaCreateContextExt failed");
    buffer_.resize(4 * static_cast<std::size_t>(m->vis.global.offwidth) * m->vis.global.offheight);
    MakeCurrent();
    mjv_defaultOption(&opt_);
    for (int i = 0; i < mjNGROUP; ++i) opt_.sitegroup[i] = 0;
    mjv_defaultCamera(&cam_);
    cam_.type = mjCAMERA_FIXED;
    cam_.fixedcamid = mj_name2id(m, mjOBJ_CAMERA, "kinect");
    mjv_defaultScene(&scn_);
    mjv_makeScene(m, &scn_, 2000);
    mjModel copy = *m;  // same render settings as OffscreenRenderer: no multisampling
    copy.vis.quality.offsamples = 0;
    mjr_defaultContext(&con_);
    mjr_makeContext(&copy, &con_, mjFONTSCALE_100);
    depth_.resize(static_cast<std::size_t>(m->vis.global.offwidth) * m->vis.global.offheight);
  }
  ~BareLoop() {
    MakeCurrent();
    mjr_freeContext(&con_);
    mjv_freeScene(&scn_);
    OSMesaDestroyContext(ctx_);
  }
  void Frame(mjData* d) {
    MakeCurrent();
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    mjv_updateScene(m_, d, &opt_, nullptr, &cam_, mjCAT_STATIC | mjCAT_DYNAMIC, &scn_);
    for (int f : {mjRND_SHADOW, mjRND_REFLECTION, mjRND_SKYBOX, mjRND_FOG, mjRND_HAZE}) scn_.flags[f] = 0;
    const mjrRect viewport = {0, 0, 640, 480};
    mjr_render(viewport, &scn_, &con_);
    mjr_readPixels(nullptr, depth_.data(), viewport, &con_);
  }

 private:
  void MakeCurrent() {
    if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, m_->vis.global.offwidth, m_->vis.global.offheight))
      throw Error("bench render: OSMesaMakeCurrent failed");
  }
  const mjModel* m_;
  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  mjvOption opt_;
  mjvCamera cam_;
  mjvScene scn_;
  mjrContext con_;
  std::vector<float> depth_;
};

struct Row {
  std::string name;
  std::vector<double> ms;
  std::string target;
  std::string verdict;
  std::vector<double> cpu_ms = {};  ///< thread CPU time, single-threaded stages only
};

void PrintRow(const Row& r) {
  const Summary s = Summarize(r.ms);
  char cpu[32] = "       -";
  if (!r.cpu_ms.empty()) std::snprintf(cpu, sizeof(cpu), "%8.2f", Summarize(r.cpu_ms).median);
  std::printf("%-52s %8.2f %8.2f %8.2f %s   %-20s %s\n", r.name.c_str(), s.median, s.p10, s.p90, cpu, r.target.c_str(),
              r.verdict.c_str());
}

// The verdicts of the rows with a target: (a) against the bare render, (b) and (c) against their
// times in ms.
void SetVerdicts(const Row& bare_row, Row* a, Row* b, Row* c) {
  const double bare_median = Summarize(bare_row.ms).median;
  const double ratio = Summarize(a->ms).median / bare_median - 1.0;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%+.1f%% %s", 100 * ratio, ratio <= 0.10 ? "ok" : "MISSED");
  a->verdict = buf;
  // (b) and (c) are single-threaded CPU work: judged by the thread's CPU time, which other
  // processes on a shared machine do not inflate (the wall-clock median is printed beside it).
  auto judge = [](const Row& r, double target_ms) {
    const double ms = Summarize(r.cpu_ms.empty() ? r.ms : r.cpu_ms).median;
    return std::string(ms <= target_ms ? "ok" : "MISSED") + (r.cpu_ms.empty() ? " (wall)" : " (cpu)");
  };
  b->verdict = judge(*b, 10.0);
  c->verdict = judge(*c, 5.0);
}

int RunBenchRender(const std::vector<std::string>& tokens) {
  Args args(tokens, {{"frames"}, {"seed"}}, "bench render");
  args.RequirePositional(0, "no positional arguments");
  const int frames = static_cast<int>(args.IntInRange("frames", 100, 1, 10000));
  const std::uint64_t seed = args.Seed("seed", 0);

  sim::SimWorld world(BenchScene());
  world.Forward();
  mjData* d = world.data();
  sim::KinectConfig config;
  sim::SyntheticKinect kinect(world.model(), config, seed);
  sim::OffscreenRenderer& renderer = kinect.renderer();
  BareLoop bare(world.model());
  const perception::CameraIntrinsics K = config.intrinsics;
  const Eigen::Isometry3d X_BC = renderer.CameraPose(*d);

  std::vector<float> depth, projector_depth;
  std::vector<std::uint8_t> rgb;
  std::vector<std::int32_t> labels;
  for (int i = 0; i < 3; ++i) {  // warm-up
    bare.Frame(d);
    renderer.RenderDepth(d, X_BC, K, &depth);
  }
  Row bare_row{"bare: mjv_updateScene + mjr_render + mjr_readPixels", {}, "reference", ""};
  Row a{"(a) depth render + read-back + metric conversion", {}, "within 10% of bare", ""};
  for (int i = 0; i < frames; ++i) {
    auto t0 = Clock::now();
    bare.Frame(d);
    auto t1 = Clock::now();
    renderer.RenderDepth(d, X_BC, K, &depth);
    auto t2 = Clock::now();
    bare_row.ms.push_back(Ms(t0, t1));
    a.ms.push_back(Ms(t1, t2));
  }
  Row a_rgb{"    depth + RGB render (same pass)", {}, "", ""};
  Row labels_row{"    label render (segmentation pass)", {}, "", ""};
  Row shadow{"    projector depth render (for shadows)", {}, "", ""};
  sim::ProjectorView projector;
  projector.intrinsics = sim::ProjectorIntrinsics(K);
  const Eigen::Isometry3d X_BP = sim::ProjectorPose(X_BC, config.noise);
  for (int i = 0; i < frames; ++i) {
    auto t0 = Clock::now();
    renderer.RenderDepth(d, X_BC, K, &depth, &rgb);
    auto t1 = Clock::now();
    renderer.RenderLabels(d, X_BC, K, &labels);
    auto t2 = Clock::now();
    renderer.RenderDepth(d, X_BP, projector.intrinsics, &projector.depth_m);
    auto t3 = Clock::now();
    a_rgb.ms.push_back(Ms(t0, t1));
    labels_row.ms.push_back(Ms(t1, t2));
    shadow.ms.push_back(Ms(t2, t3));
  }
  Row b{"(b) noise model (full, incl. shadow test)", {}, "<= 10 ms", ""};
  Rng rng(seed);
  std::vector<float> noisy;
  for (int i = 0; i < frames; ++i) {
    const double c0 = ThreadCpuMs();
    auto t0 = Clock::now();
    sim::ApplyKinectNoise(depth, K, config.noise, &projector, &rng, &noisy);
    b.ms.push_back(Ms(t0, Clock::now()));
    b.cpu_ms.push_back(ThreadCpuMs() - c0);
  }
  Row c{"(c) cloud conversion (organised, base frame, XYZ)", {}, "<= 5 ms", ""};
  perception::DepthFrame frame;
  frame.intrinsics = K;
  frame.X_BC = X_BC;
  frame.depth_m = noisy;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (int i = 0; i < frames; ++i) {
    const double c0 = ThreadCpuMs();
    auto t0 = Clock::now();
    perception::ToPointCloud(frame, {}, &cloud);
    c.ms.push_back(Ms(t0, Clock::now()));
    c.cpu_ms.push_back(ThreadCpuMs() - c0);
  }
  Row capture{"    full Capture (depth+RGB, labels, shadows, noise)", {}, "", ""};
  for (int i = 0; i < std::min(frames, 20); ++i) {
    auto t0 = Clock::now();
    const perception::DepthFrame f = kinect.Capture(d);
    capture.ms.push_back(Ms(t0, Clock::now()));
  }

  SetVerdicts(bare_row, &a, &b, &c);

  std::size_t valid = 0;
  for (float z : noisy) valid += std::isfinite(z);
  std::printf("declutter bench render: %d frames per stage, %d x %d, scene %s (%zu objects, arm at home)\n", frames,
              K.width, K.height, world.scene().name.c_str(), world.scene().objects.size());
  std::printf("renderer: %s | OpenGL %s\n", renderer.gl_renderer().c_str(), renderer.gl_version().c_str());
  std::printf("noisy frame: %zu of %zu pixels valid\n", valid, noisy.size());
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf("load average at the end: %.2f (1 min) on %ld cores: wall-clock columns include other processes' time\n\n",
              load[0], sysconf(_SC_NPROCESSORS_ONLN));
  std::printf("%-52s %8s %8s %8s %8s   %-20s %s\n", "stage [ms per frame]", "median", "p10", "p90", "cpu med", "target", "result");
  for (const Row* r : {&bare_row, &a, &a_rgb, &labels_row, &shadow, &b, &c, &capture}) PrintRow(*r);
  return static_cast<int>(ExitCode::kOk);
}

const bool kRegistered =
    RegisterBench({"render", "synthetic Kinect: render, noise model, cloud conversion per frame", kHelp, &RunBenchRender});

}  // namespace
}  // namespace declutter::tools
