// The video link's encoder and decoder on a thread of their own.
//
// Jobs run one at a time in the order they were submitted, so every result is what coding on the
// caller's thread gives: the codec's state passes from job to job as it would. The simulator then
// renders and steps on while a frame is being coded, and waits only when the frame arrives at the
// driver and its picture is needed (in lockstep, video arrives two or more frames after capture).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "imav_codec/h264.h"

namespace imav::sim {

class CodecWorker {
 public:
  // Throws codec::CodecError when the codec does not open with these options.
  explicit CodecWorker(const codec::H264Options& options);
  ~CodecWorker();  // jobs not yet run are dropped; their futures report a broken promise
  CodecWorker(const CodecWorker&) = delete;
  CodecWorker& operator=(const CodecWorker&) = delete;

  // Encodes the frame (width x height rgb8, as the options say). When `delivered`, its packet then
  // crosses the link and is decoded, and the future holds the decoder's result (or the exception
  // coding threw); otherwise the packet is lost on the way and the future is not valid.
  std::future<codec::DecodedFrame> Submit(std::vector<uint8_t> rgb, bool delivered);
  // Frames submitted so far: the next frame's index in the stream.
  int64_t frames_submitted() const { return submitted_; }

 private:
  struct Job {
    std::vector<uint8_t> rgb;
    int64_t index;
    bool delivered;
    std::promise<codec::DecodedFrame> result;
  };
  void Run();

  codec::H264Options options_;
  codec::H264Encoder encoder_;
  codec::H264Decoder decoder_;
  int64_t submitted_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Job> jobs_;
  bool stop_ = false;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace imav::sim
