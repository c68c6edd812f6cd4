// The browser source's open pages (browser_pages.hpp): a page connecting
// later gets the scene and the latest state first, a closed page gets
// nothing more, and a write in progress (a page slow to take its messages)
// does not hold the lock the server's threads and the teaching loop share.

#include <gtest/gtest.h>

#include <condition_variable>
#include <map>
#include <thread>

#include "vdt/hand/browser_pages.hpp"

namespace vdt::hand::internal {
namespace {

// Stand-ins for two WebSockets (only their addresses are used).
int socket_a = 0, socket_b = 0;
mg_connection* const kPageA = reinterpret_cast<mg_connection*>(&socket_a);
mg_connection* const kPageB = reinterpret_cast<mg_connection*>(&socket_b);

TEST(BrowserPages, APageOpenedLaterGetsTheSceneAndTheLatestStateFirst) {
  std::map<mg_connection*, std::vector<std::string>> got;
  BrowserPages pages([&](mg_connection* c, const std::string& m) { got[c].push_back(m); });
  pages.opened(kPageA);
  pages.set_scene("scene");
  pages.send_state("state 1");
  pages.send_state("state 2");
  pages.opened(kPageB);
  pages.send("answer");
  EXPECT_EQ(got[kPageA], (std::vector<std::string>{"scene", "state 1", "state 2", "answer"}));
  EXPECT_EQ(got[kPageB], (std::vector<std::string>{"scene", "state 2", "answer"}));
}

TEST(BrowserPages, AClosedPageGetsNothingMore) {
  std::vector<std::string> got;
  BrowserPages pages([&](mg_connection*, const std::string& m) { got.push_back(m); });
  pages.opened(kPageA);
  pages.send_state("state 1");
  pages.closed(kPageA);
  pages.send_state("state 2");
  pages.closed(kPageA);  // twice: nothing happens
  EXPECT_EQ(got, std::vector<std::string>{"state 1"});
}

// While a state is being written, another thread notes a page message and
// queues a command; the write waits for it (a stuck page). Were the shared
// lock held while writing, the other thread could not go on and the write
// would give up after the guard below, failing the test.
TEST(BrowserPages, AWriteInProgressDoesNotHoldTheSharedLock) {
  constexpr auto kDeadlockGuard = std::chrono::seconds(30);  // not a timing: a hang's end
  std::mutex m;
  std::condition_variable done_cv;
  bool done = false, other_went_on = false;
  std::thread other;
  BrowserPages* shared = nullptr;
  BrowserPages pages([&](mg_connection*, const std::string&) {
    other = std::thread([&] {
      shared->heard(std::chrono::steady_clock::now());
      shared->push(PageCommand::Undo);
      (void)shared->last_message();
      std::lock_guard lock(m);
      done = true;
      done_cv.notify_one();
    });
    std::unique_lock lock(m);
    other_went_on = done_cv.wait_for(lock, kDeadlockGuard, [&] { return done; });
  });
  shared = &pages;
  pages.opened(kPageA);
  pages.send_state("state");
  other.join();
  EXPECT_TRUE(other_went_on);
  EXPECT_EQ(pages.next_command(), PageCommand::Undo);
  EXPECT_TRUE(pages.last_message().has_value());
}

}  // namespace
}  // namespace vdt::hand::internal
