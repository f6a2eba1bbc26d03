// `vtherapist render FILE [--amplitude A --hold H --wait W --speed S] [--figure human|capsules]
// [--body NAME] --time T --png OUT` and `... --frames DIR`: frames of the virtual therapist playing an exercise, through the offscreen
// renderer (render/renderer.h).
#pragma once

#include <CLI/CLI.hpp>

namespace vt::cli {

// Adds the `render` subcommand to `app`; its callback stores its exit status in `*exit_status`
// (0, or 64 bad usage, 65/66 bad or missing FILE, 69 no GL context or a body file that cannot be read, 73 an output not written).
void AddRenderCommand(CLI::App& app, int* exit_status);

}  // namespace vt::cli
