// stream_trace and TraceRecorder (declared in sample_source.hpp): a trace file
// sent as a device would send it, and a live session written down as a trace.

#include <sys/stat.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "vdt/core/atomic_file.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/file_rules.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/hand/sample_source.hpp"

namespace vdt::hand {

namespace {

// The gap put between two passes of a looped trace when it has a single
// sample [s] (otherwise its last sample period is used).
constexpr double kSingleSampleLoopGap = 1.0 / 60.0;

}  // namespace

TraceLines read_trace_lines(const std::string& path) {
  InputFileStream in(path);
  TraceLines out;
  std::string text;
  int line = 0;
  // At most kMaxTraceLineBytes of a line are held, however long it is.
  for (LineRead got; (got = read_bounded_line(in, text, kMaxTraceLineBytes)) != LineRead::End;) {
    ++line;
    if (got == LineRead::TooLong)
      throw InputError({path, line, ""},
                       "line longer than " + std::to_string(kMaxTraceLineBytes) + " bytes");
    if (line == 1) {
      parse_trace_header(text, {path, line, ""});
      out.header = text;
      continue;
    }
    HandSample s = parse_trace_sample(text, {path, line, ""});
    if (!out.samples.empty() && !(s.t > out.samples.back().t))
      throw InputError({path, line, "t"}, "time is not after the previous sample's");
    out.samples.push_back(s);
    out.lines.push_back(text);
  }
  if (line == 0)
    throw InputError({path, 1, ""}, "empty trace: missing the header line");
  return out;
}

StreamSendResult stream_trace(const std::string& path, UdpSender& sender, double rate, bool loop,
                              const std::atomic<bool>* stop) {
  if (!(rate > 0))
    throw InputError({path, 0, "rate"}, "the rate must be positive, got " + std::to_string(rate));
  const TraceLines trace = read_trace_lines(path);
  StreamSendResult result;
  sender.send(trace.header);
  if (trace.samples.empty())
    return result;

  // Times of a later pass are shifted by the trace's length plus one period.
  const double t0 = trace.samples.front().t;
  const size_t n = trace.samples.size();
  const double period =
      n > 1 ? trace.samples[n - 1].t - trace.samples[n - 2].t : kSingleSampleLoopGap;
  const double pass_length = trace.samples.back().t - t0 + period;
  const auto start = LiveClock::now();
  std::ostringstream line;
  TraceWriter writer(line);
  writer.write_header();
  for (int pass = 0; pass == 0 || loop; ++pass) {
    for (size_t i = 0; i < n; ++i) {
      if (stop != nullptr && stop->load())
        return result;
      const double t = trace.samples[i].t + pass * pass_length;
      std::this_thread::sleep_until(start + std::chrono::duration_cast<LiveClock::duration>(
                                                std::chrono::duration<double>((t - t0) / rate)));
      // The first pass sends the bytes of the file; later ones re-written.
      std::string bytes = trace.lines[i];
      if (pass > 0) {
        HandSample s = trace.samples[i];
        s.t = t;
        line.str("");
        writer.write(s);
        bytes = line.str();
        bytes.pop_back();
      }
      if (sender.send(bytes))
        ++result.datagrams;
      else
        ++result.failed;
      result.duration_s = t - t0;
    }
  }
  return result;
}

namespace {

// PATH.partial, created new: PATH must be writable, and a PATH.partial a
// killed session left is kept for its operator, not replaced.
std::unique_ptr<NewFileStream> open_partial(const std::string& path, const std::string& partial) {
  check_output_path(path);
  struct stat st {};
  if (::lstat(partial.c_str(), &st) == 0)
    throw InputError({partial, 0, "--save-trace"},
                     "a recording of an earlier session is there (a killed session leaves "
                     "it): teach it with --input, move it away or choose another --save-trace");
  return std::make_unique<NewFileStream>(partial);
}

}  // namespace

TraceRecorder::TraceRecorder(const std::string& path, const TraceHeader& header)
    : path_(path),
      partial_(path + ".partial"),
      out_(open_partial(path, partial_)),
      writer_(*out_, /*flush_each_line=*/true) {
  writer_.write_header(header);
}

void TraceRecorder::record(const LiveSample& sample) {
  if (sample.line.empty()) {
    writer_.write(sample.sample);
  } else {
    *out_ << sample.line << '\n';
    out_->flush();
  }
  ++samples_;
}

void TraceRecorder::finish() {
  if (finished_)
    return;
  finished_ = true;
  out_->flush();
  const bool written = !out_->bad();
  out_.reset();
  if (!written)
    throw InputError({partial_, 0, "--save-trace"},
                     "cannot write the trace file (left as " + partial_ + ")");
  rename_into_place(partial_, path_);
}

}  // namespace vdt::hand
