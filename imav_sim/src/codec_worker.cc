#include "imav_sim/codec_worker.h"

namespace imav::sim {

CodecWorker::CodecWorker(const codec::H264Options& options)
    : options_(options), encoder_(options), decoder_(options), thread_([this] { Run(); }) {}

CodecWorker::~CodecWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

std::future<codec::DecodedFrame> CodecWorker::Submit(std::vector<uint8_t> rgb, bool delivered) {
  Job job{std::move(rgb), submitted_++, delivered, {}};
  std::future<codec::DecodedFrame> out;
  if (delivered) out = job.result.get_future();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
  return out;
}

void CodecWorker::Run() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
      if (stop_) return;
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    try {
      const codec::Packet packet =
          encoder_.Encode({job.rgb.data(), options_.width, options_.height, 3 * static_cast<size_t>(options_.width)});
      if (job.delivered) job.result.set_value(decoder_.Decode(packet.data.data(), packet.data.size(), job.index));
    } catch (...) {
      if (job.delivered) job.result.set_exception(std::current_exception());
    }
  }
}

}  // namespace imav::sim
