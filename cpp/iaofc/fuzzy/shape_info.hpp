// ShapeInfo: what each membership-function shape is, in one table. The MF validation, the
// .fis reader and writer, the tuning layer's parameter space and the Python wrapper
// (iaofc.fuzzy.SHAPE_INFO, through the binding) all read it, so a shape is described once.
#pragma once
#include <cstddef>
#include <string>

namespace iaofc::fuzzy {

// Every MF shape. Constant and Linear are Sugeno output terms (z = c, z = a.x + c).
enum class Shape {
  Gauss, Gauss2, GBell, Tri, Trap, Sig, DSig, PSig, S, Z, Pi, LinS, LinZ,
  Constant, Linear
};

// What an upper parameter means (the tuning layer bounds it by its role): a point on the
// variable's axis, a width (gaussmf sigma, gbellmf a), gbellmf's exponent b, or a sigmoid slope.
enum class ParamRole { Position, Width, Exponent, Slope };

// MATLAB's default lower MF in a type-2 system: scale 1, lag 0.2 on both sides.
constexpr double kMatlabDefaultLag = 0.2;

struct ShapeInfo {
  Shape shape;
  const char* name;            // MATLAB's ("gaussmf", ..., "constant", "linear")
  std::size_t num_params;      // 0 for Linear, whose count is num_inputs + 1 (coefficients, constant)
  const char* param_names[4];  // MATLAB's order; the tuning layer's "<Var>.<Term>.<name>"
  ParamRole roles[4];
  std::size_t ordered_feet;    // the first ordered_feet parameters must be non-decreasing (0: none)
  bool sugeno;                 // a Sugeno consequent, not a function of the output value: no lower MF
  double default_lag;          // the lag a type-2 system gives it when none is given
};

// Indexed by Shape (checked below), in the order error messages list the names.
namespace shape_table_detail {
using R = ParamRole;
constexpr double kLag = kMatlabDefaultLag;
inline constexpr ShapeInfo kShapeTable[] = {
    {Shape::Gauss, "gaussmf", 2, {"sigma", "c"}, {R::Width, R::Position}, 0, false, kLag},
    {Shape::Gauss2, "gauss2mf", 4, {"sigma1", "c1", "sigma2", "c2"},
     {R::Width, R::Position, R::Width, R::Position}, 0, false, kLag},
    {Shape::GBell, "gbellmf", 3, {"a", "b", "c"},
     {R::Width, R::Exponent, R::Position}, 0, false, kLag},
    {Shape::Tri, "trimf", 3, {"a", "b", "c"},
     {R::Position, R::Position, R::Position}, 3, false, kLag},
    {Shape::Trap, "trapmf", 4, {"a", "b", "c", "d"},
     {R::Position, R::Position, R::Position, R::Position}, 4, false, kLag},
    {Shape::Sig, "sigmf", 2, {"a", "c"}, {R::Slope, R::Position}, 0, false, kLag},
    {Shape::DSig, "dsigmf", 4, {"a1", "c1", "a2", "c2"},
     {R::Slope, R::Position, R::Slope, R::Position}, 0, false, kLag},
    {Shape::PSig, "psigmf", 4, {"a1", "c1", "a2", "c2"},
     {R::Slope, R::Position, R::Slope, R::Position}, 0, false, kLag},
    {Shape::S, "smf", 2, {"a", "b"}, {R::Position, R::Position}, 2, false, kLag},
    {Shape::Z, "zmf", 2, {"a", "b"}, {R::Position, R::Position}, 2, false, kLag},
    {Shape::Pi, "pimf", 4, {"a", "b", "c", "d"},
     {R::Position, R::Position, R::Position, R::Position}, 4, false, kLag},
    {Shape::LinS, "linsmf", 2, {"a", "b"}, {R::Position, R::Position}, 2, false, kLag},
    {Shape::LinZ, "linzmf", 2, {"a", "b"}, {R::Position, R::Position}, 2, false, kLag},
    {Shape::Constant, "constant", 1, {"c"}, {R::Position}, 0, true, 0.0},
    {Shape::Linear, "linear", 0, {}, {}, 0, true, 0.0},
};
}  // namespace shape_table_detail
using shape_table_detail::kShapeTable;
inline constexpr std::size_t kNumShapes = sizeof(kShapeTable) / sizeof(kShapeTable[0]);

constexpr bool shape_table_is_indexed_by_shape() {
  for (std::size_t i = 0; i < kNumShapes; ++i)
    if (static_cast<std::size_t>(kShapeTable[i].shape) != i) return false;
  return kNumShapes == static_cast<std::size_t>(Shape::Linear) + 1;
}
static_assert(shape_table_is_indexed_by_shape(), "kShapeTable must list every Shape in enum order");

constexpr const ShapeInfo& shape_info(Shape shape) { return kShapeTable[static_cast<std::size_t>(shape)]; }

// MATLAB name ("gaussmf", "trimf", ..., "constant", "linear").
constexpr const char* shape_name(Shape shape) { return shape_info(shape).name; }
// Inverse of shape_name; throws std::invalid_argument for an unknown name.
Shape parse_shape(const std::string& name);
// Number of parameters a shape takes; Linear takes num_inputs + 1 (coefficients, then constant).
constexpr std::size_t shape_param_count(Shape shape, std::size_t num_inputs = 0) {
  return shape == Shape::Linear ? num_inputs + 1 : shape_info(shape).num_params;
}
// True for Constant and Linear (Sugeno consequents, not functions of the output value).
constexpr bool is_sugeno_shape(Shape shape) { return shape_info(shape).sugeno; }
// "position", "width", "exponent", "slope".
const char* param_role_name(ParamRole role);

}  // namespace iaofc::fuzzy
