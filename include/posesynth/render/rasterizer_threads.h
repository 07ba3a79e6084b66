#pragma once

namespace posesynth {

// Makes llvmpipe rasterise on the thread that draws (LP_NUM_THREADS=0)
// unless the environment already sets LP_NUM_THREADS; call it before the
// first Renderer of the process, since llvmpipe reads the variable once.
// For the programs whose renders are the energies' windows (100x100 px and
// smaller): their parallelism comes from frames in threads and from torch's
// threads, and llvmpipe's own threads cost more to wake than they save.
// Measured on 2 cores: a 100x100 window of 10k triangles in 1.63 ms
// instead of 2.13 (build/tests/render_benchmark), 40 demo-size training
// steps in 19.9 s instead of 29.6 with the same log (docs/performance.md).
// Programs that render whole frames (generation, the forest's training
// data) keep llvmpipe's threads. Since the energies draw their windows with
// WindowRasterizer (energy/object_renderer.h), what these programs still
// draw with llvmpipe is little (overlays, posesynth_eval's VSD renders).
void RasterizeOnTheDrawingThread();

}  // namespace posesynth
