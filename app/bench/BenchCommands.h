#pragma once
// `terracast bench views|shading|layers|refine|extremes|soak`: per-view benchmarks of stores with every tile resident,
// each from the store's camera set (app/bench/BenchViewSet.h). Declared with their options here,
// run from the command line (app/cli/CommandLine.h).

#include <string>

#include "app/cli/CommandLine.h"
#include "app/cli/ParetoPlot.h"

namespace tc::bench {

/// Each LOD rule against exact mode (level 0 everywhere): ms per frame, steps and texel fetches per ray.
cli::CommandDecl benchViewsCommand();
/// What a hit pixel shows (issue 4): plain, colour-mapped, textured, split.
cli::CommandDecl benchShadingCommand();
/// Colour layer stacks (issue 13): time with 1, 2, ... layers drawn; GPU memory per layer.
cli::CommandDecl benchLayersCommand();
/// Surface refinement (issue 5): none, linear, bicubic; cost and quality against a dense reference.
cli::CommandDecl benchRefineCommand();
/// The speed/accuracy trade (issue 14): --max-error values, the expert switches and the
/// baselines, timed, counted and against the dense CPU reference; CSV and Pareto plots.
cli::CommandDecl benchSweepCommand();
/// What writes a plot (cli::writePlotPng in terracast; none in terracast-device, which links no
/// image library): bench sweep --plot refuses without one.
using PlotWriter = void (*)(const std::string& path, const cli::PlotSpec& spec);
void setPlotWriter(PlotWriter writer);
/// Extreme cameras against the CPU reference (issue 11): NaN pixels, refused cameras, hit masks.
cli::CommandDecl benchExtremesCommand();
/// The CPU backend against the GL backend on one view, and that view as a POV-Ray scene (issue 15).
cli::CommandDecl benchCpuCommand();
/// `bench viewshed`: the GPU viewshed beside the CPU's (issue 16).
cli::CommandDecl benchViewshedCommand();
/// A looped streamed flight with memory sampled (issue 11's soak): RSS, VRAM, RAM cache, a verdict.
cli::CommandDecl benchSoakCommand();

}  // namespace tc::bench
