#include "iaofc/fuzzy/shape_info.hpp"

#include <stdexcept>

namespace iaofc::fuzzy {

Shape parse_shape(const std::string& name) {
  for (const ShapeInfo& s : kShapeTable)
    if (name == s.name) return s.shape;
  std::string expected;
  for (const ShapeInfo& s : kShapeTable) expected += std::string(expected.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("unknown MF shape '" + name + "' (expected " + expected + ")");
}

const char* param_role_name(ParamRole role) {
  switch (role) {
    case ParamRole::Position: return "position";
    case ParamRole::Width: return "width";
    case ParamRole::Exponent: return "exponent";
    case ParamRole::Slope: return "slope";
  }
  return "?";
}

}  // namespace iaofc::fuzzy
