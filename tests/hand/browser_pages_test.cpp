// The browser source's open pages (browser_pages.hpp): a page connecting
// later gets the scene and the latest state first, a closed page gets
// nothing more, and a page slow to take its messages (a write that does not
// return) holds up neither the teaching loop's sends nor the lock it shares
// with the server's threads; the states it has not taken yet give way to
// the latest.

#include <gtest/gtest.h>

#include <condition_variable>
#include <map>

#include "vdt/hand/browser_pages.hpp"

namespace vdt::hand::internal {
namespace {

// Stand-ins for two WebSockets (only their addresses are used).
int socket_a = 0, socket_b = 0;
mg_connection* const kPageA = reinterpret_cast<mg_connection*>(&socket_a);
mg_connection* const kPageB = reinterpret_cast<mg_connection*>(&socket_b);

// The longest a test waits for a page's thread: not a timing, the end of a hang.
constexpr auto kDeadlockGuard = std::chrono::seconds(30);

// What the pages' threads wrote, by page; a write can be made to wait.
class Recorder {
 public:
  BrowserPages::Writer writer() {
    return [this](mg_connection* c, const std::string& m) {
      std::unique_lock lock(mutex_);
      writing_ = m;
      changed_.notify_all();
      changed_.wait(lock, [&] { return !held_; });
      got_[c].push_back(m);
      writing_.clear();
      changed_.notify_all();
    };
  }
  // Writes wait until release().
  void hold() {
    std::lock_guard lock(mutex_);
    held_ = true;
  }
  void release() {
    std::lock_guard lock(mutex_);
    held_ = false;
    changed_.notify_all();
  }
  // Waits until a write of `message` has begun (true) or the guard's end.
  bool writing(const std::string& message) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, kDeadlockGuard, [&] { return writing_ == message; });
  }
  // Waits until `conn` got `message`; then what it got.
  std::vector<std::string> got_until(mg_connection* conn, const std::string& message) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, kDeadlockGuard, [&] {
      const auto& g = got_[conn];
      return !g.empty() && g.back() == message;
    });
    return got_[conn];
  }
  std::vector<std::string> got(mg_connection* conn) {
    std::lock_guard lock(mutex_);
    return got_[conn];
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool held_ = false;
  std::string writing_;
  std::map<mg_connection*, std::vector<std::string>> got_;
};

TEST(BrowserPages, APageOpenedLaterGetsTheSceneAndTheLatestStateFirst) {
  Recorder r;
  BrowserPages pages(r.writer());
  pages.opened(kPageA);
  pages.set_scene("scene");
  pages.send_state("state 1");
  pages.send_state("state 2");
  pages.opened(kPageB);
  pages.send("answer");
  const auto a = r.got_until(kPageA, "answer");
  // State 1 may have given way to state 2 before page A's thread took it.
  const std::vector<std::string> all{"scene", "state 1", "state 2", "answer"};
  const std::vector<std::string> latest{"scene", "state 2", "answer"};
  EXPECT_TRUE(a == all || a == latest) << ::testing::PrintToString(a);
  EXPECT_EQ(r.got_until(kPageB, "answer"), latest);
}

TEST(BrowserPages, AClosedPageGetsNothingMore) {
  Recorder r;
  BrowserPages pages(r.writer());
  pages.opened(kPageA);
  pages.send_state("state 1");
  ASSERT_EQ(r.got_until(kPageA, "state 1"), std::vector<std::string>{"state 1"});
  pages.closed(kPageA);  // its thread has stopped when this returns
  pages.send_state("state 2");
  pages.closed(kPageA);  // twice: nothing happens
  EXPECT_EQ(r.got(kPageA), std::vector<std::string>{"state 1"});
}

// While page A's write of state 1 does not return, the teaching loop sends
// on and the server's threads use the shared lock; states 2 and 3, waiting,
// leave page A only the latest.
TEST(BrowserPages, ASlowPageHoldsUpNeitherTheSendsNorTheSharedLock) {
  Recorder r;
  BrowserPages pages(r.writer());
  r.hold();
  pages.opened(kPageA);
  pages.send_state("state 1");
  ASSERT_TRUE(r.writing("state 1"));
  pages.send_state("state 2");
  pages.heard(std::chrono::steady_clock::now());
  EXPECT_TRUE(pages.push(PageCommand::Undo));
  EXPECT_EQ(pages.next_command(), PageCommand::Undo);
  EXPECT_TRUE(pages.last_message().has_value());
  pages.send_state("state 3");
  r.release();
  EXPECT_EQ(r.got_until(kPageA, "state 3"), (std::vector<std::string>{"state 1", "state 3"}));
}

}  // namespace
}  // namespace vdt::hand::internal
