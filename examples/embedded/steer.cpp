// steer: load a .fis controller and print its steering for sensor readings.
//
//   steer <controller.fis> DF DLF DRF AngleGoal Turn DistanceGoal [more rows of 6 ...]
//
// The system and one workspace are made once; every reading reuses the workspace, as a
// robot's control loop would (evaluation then allocates nothing).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "iaofc/fuzzy/fis_format.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s <controller.fis> x1 .. xn [x1 .. xn ...]\n", argv[0]);
    return 2;
  }
  try {
    const iaofc::fuzzy::FuzzySystem fis = iaofc::fuzzy::read_fis(argv[1]);
    const std::size_t n = fis.num_inputs();
    const int given = argc - 2;
    if (given == 0 || given % static_cast<int>(n) != 0) {
      std::fprintf(stderr, "%s takes %zu inputs per reading (", fis.name().c_str(), n);
      for (std::size_t i = 0; i < n; ++i) std::fprintf(stderr, "%s%s", i ? " " : "", fis.input(i).name.c_str());
      std::fprintf(stderr, "), got %d numbers\n", given);
      return 2;
    }
    auto ws = fis.make_workspace();  // once; reused for every reading below
    std::vector<double> x(n);
    for (int row = 0; row < given / static_cast<int>(n); ++row) {
      for (std::size_t i = 0; i < n; ++i) {
        const char* s = argv[2 + row * n + i];
        char* end = nullptr;
        x[i] = std::strtod(s, &end);
        if (end == s || *end != '\0') {
          std::fprintf(stderr, "input '%s': not a number: '%s'\n", fis.input(i).name.c_str(), s);
          return 2;
        }
      }
      fis.check_inputs(x.data());
      const iaofc::fuzzy::Interval y = fis.evaluate_interval(x.data(), ws);
      std::printf("steer = %.6f   [y_l %.6f, y_r %.6f]%s\n", y.mid(), y.lower, y.upper,
                  ws.no_rule_fired(0) ? "   (no rule fired)" : "");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
