#include "frame_sources.hpp"

namespace sftc::sil::detail {
namespace {

class TrcSource final : public FrameSource {
 public:
  TrcSource(std::unique_ptr<BufferedInput> in, std::string name)
      : FrameSource(std::move(name), LogFormat::kTrc), in_(std::move(in)) {}
  std::uint64_t offset() const override { return in_->offset(); }
  bool next(LoggedFrame& /*out*/) override {
    error_ = name_ + ": PEAK TRC is not supported yet";
    return false;
  }

 private:
  std::unique_ptr<BufferedInput> in_;
};

}  // namespace

std::unique_ptr<FrameSource> make_trc_source(std::unique_ptr<BufferedInput> in, std::string name) {
  return std::make_unique<TrcSource>(std::move(in), std::move(name));
}

}  // namespace sftc::sil::detail
