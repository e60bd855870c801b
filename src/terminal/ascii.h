// Plain text frames: one glyph per sample, ROWS lines of COLS characters, '\n' endings.
#pragma once

#include <string>

#include "render/image.h"

namespace rt {

std::string encode_ascii(const Image& image);

}  // namespace rt
