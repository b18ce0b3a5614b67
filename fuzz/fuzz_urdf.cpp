// libFuzzer harness: loadUrdfString on arbitrary text. A load either throws wbik::ModelError or
// gives a model whose kinematics run; any other exception, a crash or a sanitizer report is a
// finding. Seeds: models/ and ../shared/urdf/ (scripts/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "wbik/errors.hpp"
#include "wbik/kinematics.hpp"
#include "wbik/urdf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(bytes), size);
  wbik::UrdfOptions options;
  // The last byte picks a root joint, so that the expansions of floating and planar joints run.
  if (size > 0 && bytes[size - 1] % 7 == 1) options.root_joint = wbik::RootJoint::Floating;
  if (size > 0 && bytes[size - 1] % 7 == 2) options.root_joint = wbik::RootJoint::Planar;
  try {
    const wbik::Model model = wbik::loadUrdfString(xml, options);
    wbik::Data data(model);
    if (!wbik::forwardKinematics(model, data, model.zeroPoints())) std::abort();
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv());
    for (int f = -1; f < model.numFrames() && f < 64; ++f)
      if (!wbik::frameJacobian(model, data, f, J)) std::abort();
  } catch (const wbik::ModelError&) {
    // The expected outcome for almost every input.
  }
  return 0;
}
