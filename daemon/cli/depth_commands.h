// The depth subcommands of `vtherapist`: `synth-depth` renders a skeleton stream as an OpenNI2
// recording, `track` runs the depth tracker over a recording (DESIGN.md, "Command-line
// contracts").
#pragma once

#include <CLI/CLI.hpp>

namespace vt::cli {

// `vtherapist synth-depth IN.csv -o OUT.oni [--noise kinect|none] [--resolution 320x240|640x480]
// [--distance M] [--seed N]`: depth frames of the capsule body driven by IN, 2-2.5 m from the
// sensor, written as an .oni that OpenNI2's file driver plays.
void AddSynthDepthCommand(CLI::App& app, int* exit_status);

// `vtherapist track FILE.oni -o OUT.csv`: plays FILE through OpenNI2 and writes the tracked
// skeleton stream (Kinect v2 joint names); no depth image is stored.
void AddTrackCommand(CLI::App& app, int* exit_status);

}  // namespace vt::cli
