#pragma once
// Shared helpers of the GUI tests (Qt Test): a registry of test objects run by main.cpp, the
// shipped configuration, the artefact folder for screenshots and a blank-image check.

#include <QImage>
#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <vector>

#include "config/config.hpp"

namespace dartcatch::ui_test {

using Factory = std::function<std::unique_ptr<QObject>()>;
std::vector<Factory>& registry();

/// Registers a Qt Test object: `static Register<MyTest> reg;`.
template <class T>
struct Register {
  Register() {
    registry().push_back([] { return std::make_unique<T>(); });
  }
};

/// resources/config of the source tree, loaded once.
const config::Config& shipped_config();

/// ${CMAKE_BINARY_DIR}/artifacts/<name>.png; creates the folder.
QString artifact_path(const QString& name);

/// Standard deviation of the grey value over all pixels [0, 255]: a blank or single-colour
/// image gives ≈ 0.
double pixel_stddev(const QImage& image);

/// Number of distinct colours (quantised to 4 bits per channel), capped at `cap`.
int distinct_colors(const QImage& image, int cap = 4096);

}  // namespace dartcatch::ui_test
