#pragma once
/// Shared inside vdt::hand: the open pages of the browser source (its
/// WebSockets) as a PageLink. It keeps the latest scene and state messages so
/// that a page connecting later is drawn at once, broadcasts the state, and
/// queues the page's commands for the teaching loop. Each open page has a
/// thread of its own that writes its messages, so neither the teaching loop
/// nor the lock it shares with the server's threads ever waits for a page
/// slow to take them; a state still waiting for its page is replaced by the
/// next one (only the latest is worth drawing).

#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vdt/hand/page_link.hpp"

struct mg_connection;

namespace vdt::hand::internal {

/// Most commands kept waiting for the teaching loop; more are refused (a
/// page that sends faster than anyone can click).
inline constexpr size_t kMaxQueuedCommands = 64;

class BrowserPages final : public PageLink {
 public:
  /// Writes one text message to a page (civetweb's WebSocket write; tests
  /// pass their own).
  using Writer = std::function<void(mg_connection* conn, const std::string& message)>;
  BrowserPages();
  explicit BrowserPages(Writer write);

  void set_scene(std::string message) override;
  void send_state(std::string message) override;
  void send(std::string message) override;
  std::optional<PageCommand> next_command() override;
  std::optional<std::chrono::steady_clock::time_point> last_message() const override;

  /// A WebSocket has opened: it gets the scene and the latest state, then
  /// every later broadcast. Called on the server's thread.
  void opened(mg_connection* conn);
  /// The WebSocket is closing: nothing more is written to it (a write in
  /// progress is waited for).
  void closed(const mg_connection* conn);
  /// A page sent a message (any kind) at `arrival`.
  void heard(std::chrono::steady_clock::time_point arrival);
  /// Queues a command; false when the queue is full.
  bool push(PageCommand command);

 private:
  // One open page and the thread that writes to it, in order; destroying it
  // waits for a write in progress and drops what still waits.
  class PageWriter {
   public:
    PageWriter(mg_connection* conn, const Writer& write);
    ~PageWriter();
    PageWriter(const PageWriter&) = delete;
    PageWriter& operator=(const PageWriter&) = delete;
    mg_connection* conn() const { return conn_; }
    // Queues `message`; a state replaces a state still waiting at the end.
    void post(const std::string& message, bool state);

   private:
    void run();
    mg_connection* conn_;
    const Writer& write_;
    std::mutex mutex_;
    std::condition_variable posted_;
    std::deque<std::pair<std::string, bool>> queue_;  // message, is a state
    bool stop_ = false;
    std::thread thread_;
  };
  // Keeps `message` in `latest` (scene_ or state_) and posts it to every open page.
  void keep_and_broadcast(std::string& latest, const std::string& message, bool state);

  Writer write_;
  mutable std::mutex mutex_;  // what follows; held only to post, never to write
  std::vector<std::unique_ptr<PageWriter>> open_;
  std::string scene_, state_;
  std::deque<PageCommand> commands_;
  std::optional<std::chrono::steady_clock::time_point> last_message_;
};

}  // namespace vdt::hand::internal
