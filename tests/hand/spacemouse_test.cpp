#include "vdt/hand/spacemouse.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "vdt/core/error.hpp"
#include "vdt/hand/sample_source.hpp"

// Last: libspnav pulls in Xlib, whose macros (None, Bool) clash with C++ names.
#include <spnav.h>

namespace vdt::hand {
namespace {

spnav_event motion(int x, int y, int z, int rx, int ry, int rz) {
  spnav_event e{};
  e.motion.type = SPNAV_EVENT_MOTION;
  e.motion.x = x;
  e.motion.y = y;
  e.motion.z = z;
  e.motion.rx = rx;
  e.motion.ry = ry;
  e.motion.rz = rz;
  return e;
}

spnav_event button(int bnum, bool press) {
  spnav_event e{};
  e.button.type = SPNAV_EVENT_BUTTON;
  e.button.bnum = bnum;
  e.button.press = press ? 1 : 0;
  return e;
}

TEST(SpaceMouseMapper, FullDeflectionMovesThePalmAtTheSetSpeedAlongTheMappedAxis) {
  SpaceMouseParams params;
  params.translation_speed = 0.2;
  const Isometry3d X0 = make_pose(Vector3d(0.3, 0.1, 0.2));
  SpaceMouseMapper mapper(X0, params);
  EXPECT_TRUE(mapper.sample(0.0).X_WP.isApprox(X0));
  // Device z towards the user is world -x: pulling the puck moves the palm back.
  mapper.handle(motion(0, 0, static_cast<int>(params.full_scale), 0, 0, 0));
  const HandSample s = mapper.sample(0.5);
  EXPECT_NEAR(s.X_WP.translation().x(), 0.3 - 0.1, 1e-12);
  EXPECT_NEAR(s.X_WP.translation().y(), 0.1, 1e-12);
  EXPECT_NEAR(s.X_WP.translation().z(), 0.2, 1e-12);
  // Device x (right) is world -y, y (up) is world +z.
  mapper.handle(motion(175, 350, 0, 0, 0, 0));
  const HandSample s2 = mapper.sample(1.0);
  EXPECT_NEAR(s2.X_WP.translation().y(), 0.1 - 0.05, 1e-12);
  EXPECT_NEAR(s2.X_WP.translation().z(), 0.2 + 0.1, 1e-12);
  // A zero motion event stops it; time then moves nothing.
  mapper.handle(motion(0, 0, 0, 0, 0, 0));
  EXPECT_TRUE(mapper.sample(3.0).X_WP.isApprox(s2.X_WP));
}

TEST(SpaceMouseMapper, RotationRatesTurnThePalmAboutItsCentre) {
  SpaceMouseParams params;
  params.rotation_speed = deg_to_rad(90);
  const Isometry3d X0 = make_pose(Vector3d(0.3, 0, 0.2));
  SpaceMouseMapper mapper(X0, params);
  mapper.sample(0.0);
  // Twisting about device y (up) turns about world +z: 90 deg/s for 1 s.
  mapper.handle(motion(0, 0, 0, 0, 350, 0));
  const HandSample s = mapper.sample(1.0);
  EXPECT_TRUE(s.X_WP.translation().isApprox(X0.translation()));
  EXPECT_TRUE(s.X_WP.linear().isApprox(rot_z(deg_to_rad(90)), 1e-12));
  EXPECT_NEAR(s.X_WP.linear().determinant(), 1.0, 1e-12);
}

TEST(SpaceMouseMapper, ButtonOneTogglesTheGraspButtonTwoAlternatesTheGripperKeys) {
  SpaceMouseMapper mapper;
  EXPECT_EQ(mapper.sample(0).mean_flex(), 0.0);
  mapper.handle(button(0, true));
  mapper.handle(button(0, false));  // releases change nothing
  HandSample s = mapper.sample(0.01);
  EXPECT_EQ(s.flex_count, 5);
  EXPECT_EQ(s.mean_flex(), 1.0);
  EXPECT_FALSE(s.grip_close || s.grip_open);
  mapper.handle(button(1, true));
  s = mapper.sample(0.02);
  EXPECT_TRUE(s.grip_close);
  EXPECT_FALSE(s.grip_open);
  EXPECT_FALSE(mapper.sample(0.03).grip_close);  // a key is in one sample only
  mapper.handle(button(1, true));
  EXPECT_TRUE(mapper.sample(0.04).grip_open);
  mapper.handle(button(0, true));
  EXPECT_EQ(mapper.sample(0.05).mean_flex(), 0.0);
}

TEST(SpaceMouseMapper, RefusesNonPositiveSpeeds) {
  SpaceMouseParams params;
  params.translation_speed = 0;
  EXPECT_THROW(SpaceMouseMapper(Isometry3d::Identity(), params), InputError);
}

// A stand-in for spacenavd on a socket named by SPNAV_SOCKET: answers the
// protocol request, then sends events in the daemon's wire format (8 int32:
// type, then data).
class FakeSpacenavd {
 public:
  explicit FakeSpacenavd(const std::string& path) : path_(path) {
    listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path.c_str());
    ::unlink(path.c_str());
    EXPECT_EQ(::bind(listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    EXPECT_EQ(::listen(listen_fd_, 1), 0);
  }
  ~FakeSpacenavd() {
    if (client_fd_ >= 0)
      ::close(client_fd_);
    ::close(listen_fd_);
    ::unlink(path_.c_str());
  }
  // Accepts the client and answers its protocol request (run beside spnav_open).
  void serve_handshake() {
    client_fd_ = ::accept(listen_fd_, nullptr, nullptr);
    std::int32_t request = 0;
    if (::read(client_fd_, &request, sizeof request) == sizeof request) {
      EXPECT_EQ(::write(client_fd_, &request, sizeof request), sizeof request);
    }
  }
  void send(std::int32_t type, std::initializer_list<std::int32_t> data) {
    std::int32_t packet[8] = {type};
    int i = 1;
    for (std::int32_t d : data)
      packet[i++] = d;
    EXPECT_EQ(::write(client_fd_, packet, sizeof packet), static_cast<ssize_t>(sizeof packet));
  }

 private:
  std::string path_;
  int listen_fd_ = -1;
  int client_fd_ = -1;
};

// spacenavd's event types on the wire (its proto.h: UEV_MOTION, UEV_PRESS).
constexpr std::int32_t kWireMotion = 0;
constexpr std::int32_t kWirePress = 1;

TEST(SpaceMouseSource, ReadsAFakeDaemonThroughLibspnav) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("vdt_spnav_" + std::to_string(::getpid())))
          .string();
  FakeSpacenavd daemon(path);
  ::setenv("SPNAV_SOCKET", path.c_str(), 1);
  std::thread handshake([&] { daemon.serve_handshake(); });
  SourceOptions options;
  options.X_WP_start = make_pose(Vector3d(0.3, 0, 0.2));
  auto source = open_sample_source("spacemouse?translation=100&rotation=45", options);
  handshake.join();
  EXPECT_EQ(source->describe(), "spacemouse");

  // Button 1, then full deflection away from the user (world +x).
  daemon.send(kWirePress, {0});
  daemon.send(kWireMotion, {0, 0, -350, 0, 0, 0, 8});
  std::optional<LiveSample> first, last;
  for (int i = 0; i < 20; ++i) {
    auto s = source->next(1.0);
    ASSERT_TRUE(s);
    (first ? last : first) = s;
  }
  // Sample k is at k / 100 s on the device clock; the palm moved +x at 0.1 m/s.
  EXPECT_EQ(first->sample.t, 0.0);
  EXPECT_NEAR(last->sample.t, 19 / kSpaceMouseSampleRate, 1e-12);
  EXPECT_EQ(last->sample.mean_flex(), 1.0);
  EXPECT_GT(last->sample.X_WP.translation().x(), 0.3);
  EXPECT_LE(last->sample.X_WP.translation().x(), 0.3 + 0.1 * last->sample.t + 1e-12);
  EXPECT_EQ(source->counts().received, 2u);
  EXPECT_EQ(source->counts().used, 20u);
  source.reset();
  ::unsetenv("SPNAV_SOCKET");
}

TEST(SpaceMouseSource, WithoutADaemonOpeningFailsWithAClearError) {
  if (std::filesystem::exists("/var/run/spnav.sock"))
    GTEST_SKIP() << "a real spacenavd is running";
  ::setenv("SPNAV_SOCKET", "/nonexistent/vdt_spnav.sock", 1);
  try {
    open_sample_source("spacemouse");
    ADD_FAILURE() << "opened without a daemon";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spacenavd"), std::string::npos) << e.what();
  }
  ::unsetenv("SPNAV_SOCKET");
}

}  // namespace
}  // namespace vdt::hand
