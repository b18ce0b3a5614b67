#include "wbik/urdf.hpp"

#include "wbik/errors.hpp"
#include "wbik/model_builder.hpp"

namespace wbik {

ModelSpec parseUrdfFile(const std::string& path, const UrdfOptions&) {
  throw ModelError("URDF loading not implemented yet: " + path);
}
ModelSpec parseUrdfString(const std::string&, const UrdfOptions&) {
  throw ModelError("URDF loading not implemented yet");
}
Model loadUrdfFile(const std::string& path, const UrdfOptions& options) {
  return ModelBuilder(parseUrdfFile(path, options)).build();
}
Model loadUrdfString(const std::string& xml, const UrdfOptions& options) {
  return ModelBuilder(parseUrdfString(xml, options)).build();
}

}  // namespace wbik
