#pragma once
// OpenGL of the application's 3D views: whether a core-profile 3.3 context can be made here, the
// default surface format, the multisampling choice and the renderer seen. The windows fall back
// to the 2D view where this says no (BoardViewStack).

#include <QString>

namespace dartcatch::ui {

/// True if a core-profile OpenGL ≥ 3.3 context can be created here; `why` says why not.
/// DARTCATCH_NO_GL=1 in the environment forces false (tests of the fallback).
[[nodiscard]] bool opengl_available(QString* why = nullptr);

/// The default surface format of the application: core 3.3, depth buffer (no multisampling: the
/// 3D view chooses its own sample count, see gl_samples()).
void set_default_gl_format();

/// Multisampling of the 3D view: `samples` ≥ 0 (0 = off) as chosen (`dartcatch --gl-samples N`),
/// or -1 = automatic: off on a software rasteriser (Mesa llvmpipe/softpipe/swrast, where 4×
/// costs most of the frame), 4 on a GPU. Call before the views are made.
void set_gl_samples(int samples);
/// The sample count the 3D view uses (after opengl_available() has seen the renderer).
[[nodiscard]] int gl_samples();
/// GL_RENDERER of the context opengl_available() made (empty before, or without OpenGL).
[[nodiscard]] QString gl_renderer();
/// True if gl_renderer() names a software rasteriser (llvmpipe, softpipe, swrast).
[[nodiscard]] bool gl_software_renderer();

}  // namespace dartcatch::ui
