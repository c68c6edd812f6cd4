#pragma once
/// Shared inside vdt::hand: the `browser[:[HOST:]PORT][?options]` source of
/// open_sample_source (docs/hand.md, "Hand tracking in the browser"). An HTTP
/// and WebSocket server (civetweb) serves the page of web/ and MediaPipe's
/// files, takes landmark messages on /ws, maps them to hand samples
/// (landmarks.hpp) and passes each through the stream's StreamGate.

#include <memory>
#include <string>

#include "vdt/hand/sample_source.hpp"

namespace vdt::hand::internal {

/// Port the page is served on when the URI names none.
inline constexpr int kDefaultBrowserPort = 8765;

/// Opens the browser source; `rest` is the URI after "browser" and before
/// '?', `query` the part after '?'. Throws InputError (field "--input") as
/// open_sample_source does.
std::unique_ptr<SampleSource> open_browser_source(const std::string& uri, const std::string& rest,
                                                  const std::string& query,
                                                  const SourceOptions& options);

}  // namespace vdt::hand::internal
