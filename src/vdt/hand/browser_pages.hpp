#pragma once
/// Shared inside vdt::hand: the open pages of the browser source (its
/// WebSockets) as a PageLink. It keeps the latest scene and state messages so
/// that a page connecting later is drawn at once, broadcasts the state, and
/// queues the page's commands for the teaching loop. Messages are written
/// outside the lock that the server's threads and the teaching loop share
/// (the open pages are copied under it), so a page slow to take its
/// messages never holds up the landmarks, the commands or the idle clock.

#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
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
  // One open page: its writes one at a time, none after it closed.
  struct Page {
    mg_connection* conn = nullptr;
    std::mutex write;
    bool open = true;
  };
  // The open pages now (copied with mutex_ held).
  std::vector<std::shared_ptr<Page>> open_pages() const;
  // Keeps `message` in `latest` (scene_ or state_) and writes it to every open page.
  void keep_and_broadcast(std::string& latest, const std::string& message);
  // Writes `message` to `pages` (without mutex_ held).
  void broadcast(const std::vector<std::shared_ptr<Page>>& pages, const std::string& message);

  Writer write_;
  mutable std::mutex mutex_;  // what follows, never held while writing
  std::vector<std::shared_ptr<Page>> open_;
  std::string scene_, state_;
  std::deque<PageCommand> commands_;
  std::optional<std::chrono::steady_clock::time_point> last_message_;
};

}  // namespace vdt::hand::internal
