#pragma once
// Simulation truth for the rows of a throw file: the simulated world knows the true board pose,
// the true dart and the plant's cable forces; a robot knows none of it (it passes nullptr).

#include "io/log/throw_log.hpp"

namespace dartcatch::runtime {

class TruthSource {
 public:
  virtual ~TruthSource() = default;
  virtual void fill_truth(io::CycleSample& c) const = 0;  ///< real-time safe
  virtual void fill_truth(io::FrameSample& f) const = 0;  ///< real-time safe
};

}  // namespace dartcatch::runtime
