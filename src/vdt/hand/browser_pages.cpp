// The browser source's open pages. The lock over the pages, the latest
// messages, the commands and the idle clock is never held while writing:
// the teaching loop copies the open pages under it and writes after, each
// page behind its own write lock, so a WebSocket that closes (closed(), on
// the server's thread) waits for a write in progress and is never written to
// afterwards; civetweb serialises writes to one connection itself, so the
// teaching loop's broadcasts and the server's acks do not interleave.

#include "vdt/hand/browser_pages.hpp"

#include <algorithm>

#include <civetweb.h>

namespace vdt::hand::internal {

namespace {

void write_text(mg_connection* conn, const std::string& message) {
  mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, message.data(), message.size());
}

}  // namespace

BrowserPages::BrowserPages() : BrowserPages(&write_text) {}

BrowserPages::BrowserPages(Writer write) : write_(std::move(write)) {}

void BrowserPages::set_scene(std::string message) {
  keep_and_broadcast(scene_, message);
}

void BrowserPages::send_state(std::string message) {
  keep_and_broadcast(state_, message);
}

void BrowserPages::keep_and_broadcast(std::string& latest, const std::string& message) {
  std::vector<std::shared_ptr<Page>> pages;
  {
    std::lock_guard lock(mutex_);
    latest = message;  // into its capacity: no allocation once grown
    pages = open_;
  }
  broadcast(pages, message);
}

void BrowserPages::send(std::string message) {
  broadcast(open_pages(), message);
}

std::optional<PageCommand> BrowserPages::next_command() {
  std::lock_guard lock(mutex_);
  if (commands_.empty())
    return std::nullopt;
  const PageCommand c = commands_.front();
  commands_.pop_front();
  return c;
}

std::optional<std::chrono::steady_clock::time_point> BrowserPages::last_message() const {
  std::lock_guard lock(mutex_);
  return last_message_;
}

void BrowserPages::opened(mg_connection* conn) {
  // The page is listed with its write lock taken, so that a broadcast
  // listing it waits until it has the scene and the state they follow.
  auto page = std::make_shared<Page>();
  page->conn = conn;
  std::unique_lock write(page->write);
  std::string scene, state;
  {
    std::lock_guard lock(mutex_);
    scene = scene_;
    state = state_;
    open_.push_back(page);
  }
  if (!scene.empty())
    write_(conn, scene);
  if (!state.empty())
    write_(conn, state);
}

void BrowserPages::closed(const mg_connection* conn) {
  std::shared_ptr<Page> page;
  {
    std::lock_guard lock(mutex_);
    const auto it = std::find_if(open_.begin(), open_.end(),
                                 [&](const auto& p) { return p->conn == conn; });
    if (it == open_.end())
      return;
    page = *it;
    open_.erase(it);
  }
  std::lock_guard write(page->write);
  page->open = false;
}

void BrowserPages::heard(std::chrono::steady_clock::time_point arrival) {
  std::lock_guard lock(mutex_);
  last_message_ = arrival;
}

bool BrowserPages::push(PageCommand command) {
  std::lock_guard lock(mutex_);
  if (commands_.size() >= kMaxQueuedCommands)
    return false;
  commands_.push_back(command);
  return true;
}

std::vector<std::shared_ptr<BrowserPages::Page>> BrowserPages::open_pages() const {
  std::lock_guard lock(mutex_);
  return open_;
}

void BrowserPages::broadcast(const std::vector<std::shared_ptr<Page>>& pages,
                             const std::string& message) {
  for (const std::shared_ptr<Page>& page : pages) {
    std::lock_guard write(page->write);
    if (page->open)
      write_(page->conn, message);
  }
}

}  // namespace vdt::hand::internal
