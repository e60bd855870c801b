// `render --events FILE --cast OUT.cast` (or --keys): an event script played through the
// viewer and written as an asciicast v2 recording with fixed timestamps, so that the same
// script gives the same file, byte for byte, on every run and thread count.
//
// The timeline is a grid of frames, 1/30 s apart. The recording opens at 0 with the bytes
// the viewer's terminal session writes on entering (alternate screen, hidden cursor, mouse
// modes) and the first frame in full. Each step then comes `step_frames` frames after the
// last thing written: a marker event with the step's text, an "r" event for a resize, and a
// frame after every event of the step that changed the screen, each one frame after the
// previous (so a drag plays as motion), sent as the difference from the screen before, as
// the interactive viewer sends it. The session's leaving bytes end the recording, one more
// step after the last frame (or at once when a step quits).
#pragma once

#include <string>
#include <vector>

#include "app/asciicast.h"
#include "app/script.h"
#include "app/viewer.h"
#include "scene/scene.h"
#include "terminal/frame_encoder.h"

namespace rt {

inline constexpr int kCastFramesPerSecond = 30;
// The time of frame `n` of the grid, to the nearest microsecond.
CastTime cast_frame_time(long long n);

struct ScriptCastOptions {
  int step_frames = 15;                 // the pause before each step, in frames (15: half a second)
  std::string enter;                    // the bytes that set up the viewer's terminal session
  std::string leave;                    // and those that restore the terminal
  FrameOptions frame;                   // the colour tolerance of the frames
  std::string term = "xterm-256color";  // the header's TERM
};

std::string script_cast(const Scene& scene, const ViewerSettings& settings,
                        const std::vector<ScriptStep>& steps, const ScriptCastOptions& options);

}  // namespace rt
