#pragma once
// The FrameSource of each format over a BufferedInput (private to sil/src; frame_source.cpp
// picks one by the content).
#include <memory>
#include <string>

#include "byte_input.hpp"
#include "canlog/frame_source.hpp"

namespace sftc::sil::detail {

std::unique_ptr<FrameSource> make_candump_source(std::unique_ptr<BufferedInput> in,
                                                 std::string name);
std::unique_ptr<FrameSource> make_asc_source(std::unique_ptr<BufferedInput> in, std::string name);
std::unique_ptr<FrameSource> make_blf_source(std::unique_ptr<BufferedInput> in, std::string name);
std::unique_ptr<FrameSource> make_trc_source(std::unique_ptr<BufferedInput> in, std::string name);

}  // namespace sftc::sil::detail
