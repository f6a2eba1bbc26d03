// The depth subcommands of `vtherapist`: `synth-depth` renders a skeleton stream as an OpenNI2
// recording, `track` runs the depth tracker over a recording, `eval-tracker` measures it
// (DESIGN.md, "Command-line contracts").
#pragma once

#include <CLI/CLI.hpp>

namespace vt::cli {

// `vtherapist synth-depth IN.(csv|bvh) -o OUT.oni [--body NAME|A+B@W|random] [--scene KIND|random]
// [--sensor kinect1|tof|capsule-legacy] [--resolution 320x240|640x480] [--seed N]
// [--truth TRUTH.csv]`: depth frames of a dressed human body driven by IN in a room through a
// sensor model (or the old capsule body), written as an .oni that OpenNI2's file driver plays.
void AddSynthDepthCommand(CLI::App& app, int* exit_status);

// `vtherapist track FILE.oni -o OUT.csv [--model MODEL]`: plays FILE through OpenNI2 and writes
// the tracked skeleton stream (Kinect v2 joint names; a joint the tracker is not confident of is
// an empty field); no depth image is stored. MODEL is a body-part model (train-parts).
void AddTrackCommand(CLI::App& app, int* exit_status);

// `vtherapist eval-tracker --manifest FILE [--json] [--jobs N] [--split S] [--max-frames N]
// [--model MODEL] [--baseline]`: the tracker's errors on synthetic recordings with ground truth,
// per split and scene; with --model through the body-part model, with --baseline also without it
// on the same frames.
void AddEvalTrackerCommand(CLI::App& app, int* exit_status);

// `vtherapist eval-real-frames --annotations FILE [--frames DIR] [--model MODEL] [--baseline]`:
// the tracker on the real depth frames of DIR (shared/data/depth-real), scored against hand
// annotations in the image plane, per joint.
void AddEvalRealFramesCommand(CLI::App& app, int* exit_status);

// `vtherapist depth-picture FILE.oni --png OUT [--frame N] [--skeleton CSV] [--parts MODEL]`:
// one depth frame as a picture, a skeleton stream's frame and the person's body parts beside it.
void AddDepthPictureCommand(CLI::App& app, int* exit_status);

// `vtherapist train-parts --manifest FILE --out MODEL [--trees N] [--depth D] [--seed S]
// [--split S] [--frame-step K] [--pixels N] [--max-frames N] [--variants N] [--jobs N]`: the
// tracker's body-part classifier trained on a manifest's synthetic frames; deterministic for a
// seed.
void AddTrainPartsCommand(CLI::App& app, int* exit_status);

}  // namespace vt::cli
