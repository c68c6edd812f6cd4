// The browser source's open pages. The lock over the pages, the latest
// messages, the commands and the idle clock is held only to queue a message
// for each page; each page's thread writes them, so the teaching loop never
// waits for a page's socket. A WebSocket that closes (closed(), on the
// server's thread) stops its page's thread, waiting for a write in
// progress, and is never written to afterwards; civetweb serialises writes
// to one connection itself, so these writes and the server's acks do not
// interleave.

#include "vdt/hand/browser_pages.hpp"

#include <algorithm>

#include <civetweb.h>

namespace vdt::hand::internal {

namespace {

void write_text(mg_connection* conn, const std::string& message) {
  mg_websocket_write(conn, MG_WEBSOCKET_OPCODE_TEXT, message.data(), message.size());
}

}  // namespace

BrowserPages::PageWriter::PageWriter(mg_connection* conn, const Writer& write)
    : conn_(conn), write_(write), thread_([this] { run(); }) {}

BrowserPages::PageWriter::~PageWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  posted_.notify_one();
  thread_.join();
}

void BrowserPages::PageWriter::post(const std::string& message, bool state) {
  {
    std::lock_guard lock(mutex_);
    if (state && !queue_.empty() && queue_.back().second)
      queue_.back().first = message;
    else
      queue_.emplace_back(message, state);
  }
  posted_.notify_one();
}

void BrowserPages::PageWriter::run() {
  for (;;) {
    std::string message;
    {
      std::unique_lock lock(mutex_);
      posted_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_)
        return;
      message = std::move(queue_.front().first);
      queue_.pop_front();
    }
    write_(conn_, message);
  }
}

BrowserPages::BrowserPages() : BrowserPages(&write_text) {}

BrowserPages::BrowserPages(Writer write) : write_(std::move(write)) {}

void BrowserPages::set_scene(std::string message) {
  keep_and_broadcast(scene_, message, false);
}

void BrowserPages::send_state(std::string message) {
  keep_and_broadcast(state_, message, true);
}

void BrowserPages::keep_and_broadcast(std::string& latest, const std::string& message, bool state) {
  std::lock_guard lock(mutex_);
  latest = message;  // into its capacity: no allocation once grown
  for (const auto& page : open_)
    page->post(message, state);
}

void BrowserPages::send(std::string message) {
  std::lock_guard lock(mutex_);
  for (const auto& page : open_)
    page->post(message, false);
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
  auto page = std::make_unique<PageWriter>(conn, write_);
  std::lock_guard lock(mutex_);
  if (!scene_.empty())
    page->post(scene_, false);
  if (!state_.empty())
    page->post(state_, true);
  open_.push_back(std::move(page));
}

void BrowserPages::closed(const mg_connection* conn) {
  std::unique_ptr<PageWriter> page;
  {
    std::lock_guard lock(mutex_);
    const auto it =
        std::find_if(open_.begin(), open_.end(), [&](const auto& p) { return p->conn() == conn; });
    if (it == open_.end())
      return;
    page = std::move(*it);
    open_.erase(it);
  }
  page.reset();  // its thread stops, after a write in progress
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

}  // namespace vdt::hand::internal
