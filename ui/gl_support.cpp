#include "ui/gl_support.hpp"

#include <QObject>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>

namespace dartcatch::ui {

namespace {
int g_samples = -1;  // set_gl_samples: -1 automatic
QString g_renderer;  // GL_RENDERER seen by opengl_available
}  // namespace

void set_default_gl_format() {
  QSurfaceFormat f;
  f.setRenderableType(QSurfaceFormat::OpenGL);
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  f.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(f);
}

void set_gl_samples(int samples) { g_samples = samples < 0 ? -1 : samples; }
QString gl_renderer() { return g_renderer; }
bool gl_software_renderer() {
  const QString r = g_renderer.toLower();
  return r.contains("llvmpipe") || r.contains("softpipe") || r.contains("swrast");
}
int gl_samples() {
  if (g_samples >= 0) return g_samples;
  return gl_software_renderer() ? 0 : 4;
}

bool opengl_available(QString* why) {
  auto fail = [&](const QString& text) {
    if (why) *why = text;
    return false;
  };
  if (qEnvironmentVariableIntValue("DARTCATCH_NO_GL") != 0) {
    return fail(QObject::tr("OpenGL disabled (DARTCATCH_NO_GL=1)"));
  }
  QOpenGLContext ctx;
  QSurfaceFormat f = QSurfaceFormat::defaultFormat();
  f.setVersion(3, 3);
  f.setProfile(QSurfaceFormat::CoreProfile);
  ctx.setFormat(f);
  if (!ctx.create() || !ctx.isValid()) return fail(QObject::tr("no OpenGL context"));
  const auto v = ctx.format().version();
  if (v < qMakePair(3, 3)) {
    return fail(QObject::tr("OpenGL %1.%2 < 3.3 core").arg(v.first).arg(v.second));
  }
  QOffscreenSurface surface;
  surface.setFormat(ctx.format());
  surface.create();
  if (!surface.isValid() || !ctx.makeCurrent(&surface)) {
    return fail(QObject::tr("OpenGL context cannot be made current"));
  }
  g_renderer =
      QString::fromLatin1(reinterpret_cast<const char*>(ctx.functions()->glGetString(GL_RENDERER)));
  ctx.doneCurrent();
  return true;
}

}  // namespace dartcatch::ui
